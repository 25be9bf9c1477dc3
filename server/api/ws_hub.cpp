// WebSocket hub on websocketpp's Asio transport, sharing the console's io_context.
//
// This translation unit is compiled as C++17: websocketpp 0.8.2 does not compile as C++20 under
// GCC 12 (template-ids on constructors), and upstream is unmaintained. libstdc++ types are ABI
// compatible across -std modes, and only std types and asio::io_context cross the header.
#include "api/ws_hub.hpp"

#include <map>
#include <set>
#include <stdexcept>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace g2u::api {

namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
}  // namespace

struct WsHub::Impl {
  Options options;
  Authorizer authorize;
  Server server;
  asio::io_context& io;
  // Per-connection count of consecutive skipped state messages.
  std::map<Hdl, int, std::owner_less<Hdl>> clients;
  Stats stats;
  std::uint16_t port = 0;
  bool running = false;

  Impl(asio::io_context& io_context, Options o, Authorizer a)
      : options(std::move(o)), authorize(std::move(a)), io(io_context) {}

  bool validate(const Hdl& hdl) {
    Server::connection_ptr con = server.get_con_from_hdl(hdl);
    const std::string& resource = con->get_resource();
    const std::string& host = con->get_request_header("Host");
    const std::string& origin = con->get_request_header("Origin");
    const std::string& authorization = con->get_request_header("Authorization");
    AccessRequest r;
    r.kind = AccessRequest::Kind::websocket;
    r.host = host;
    r.origin = origin;
    r.authorization = authorization;
    if (const auto q = resource.find('?'); q != std::string::npos)
      r.query = std::string_view(resource).substr(q + 1);
    const int status = authorize ? authorize(r) : 0;
    if (status == 0) return true;
    ++stats.handshakes_refused;
    con->set_status(static_cast<websocketpp::http::status_code::value>(status));
    return false;
  }

  void send_to(const Hdl& hdl, const std::string& msg, bool droppable) {
    std::error_code ec;
    Server::connection_ptr con = server.get_con_from_hdl(hdl, ec);
    if (ec || !con) return;
    auto it = clients.find(hdl);
    // Events are never skipped, but a client whose queue grows far past the limit is cut off, so
    // memory stays bounded whatever it does.
    if (con->get_buffered_amount() > 4 * options.max_buffered_bytes) {
      if (it != clients.end()) clients.erase(it);
      ++stats.clients_dropped;
      con->terminate(ec);
      return;
    }
    if (droppable && con->get_buffered_amount() > options.max_buffered_bytes) {
      ++stats.messages_skipped;
      if (it != clients.end() && ++it->second >= options.max_skipped_in_a_row) {
        ++stats.clients_dropped;
        // A client that does not read will not answer the close handshake either: forget it now
        // and cut the TCP connection rather than wait for the close timeout.
        clients.erase(it);
        con->terminate(ec);
      }
      return;
    }
    if (it != clients.end()) it->second = 0;
    ec = con->send(msg, websocketpp::frame::opcode::text);
    if (!ec) ++stats.messages_sent;
  }
};

WsHub::WsHub(asio::io_context& io, Options options, Authorizer authorize)
    : impl_(std::make_unique<Impl>(io, std::move(options), std::move(authorize))) {
  Server& s = impl_->server;
  s.clear_access_channels(websocketpp::log::alevel::all);
  s.clear_error_channels(websocketpp::log::elevel::all);
  s.init_asio(&impl_->io);
  s.set_reuse_addr(true);
  s.set_validate_handler([this](const Hdl& h) { return impl_->validate(h); });

  s.set_open_handler([this](const Hdl& h) {
    // Small kernel send buffers: a client that stops reading shows up in our own bounded queue
    // within seconds instead of hiding megabytes of stale states in the kernel. (Set here: the
    // socket-init handler runs before the socket is accepted.)
    std::error_code ec;
    Server::connection_ptr con = impl_->server.get_con_from_hdl(h, ec);
    if (con) {
      con->get_raw_socket().set_option(asio::socket_base::send_buffer_size(64 * 1024), ec);
      con->get_raw_socket().set_option(asio::ip::tcp::no_delay(true), ec);
    }
    impl_->clients.emplace(h, 0);
  });
  s.set_close_handler([this](const Hdl& h) { impl_->clients.erase(h); });
  s.set_fail_handler([this](const Hdl& h) { impl_->clients.erase(h); });
  s.set_http_handler([this](const Hdl& h) {
    Server::connection_ptr con = impl_->server.get_con_from_hdl(h);
    con->set_status(websocketpp::http::status_code::upgrade_required);
    con->set_body(
        "{\"error\":{\"code\":\"upgrade_required\",\"message\":\"this port serves the WebSocket only\"}}");
  });
}

WsHub::~WsHub() { stop(); }

void WsHub::start() {
  std::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(impl_->options.host, ec);
  if (ec) throw std::runtime_error("WebSocket: bad address '" + impl_->options.host + "'");
  impl_->server.listen(asio::ip::tcp::endpoint(addr, impl_->options.port), ec);
  if (ec) {
    throw std::runtime_error("WebSocket: cannot listen on " + impl_->options.host + ":" +
                             std::to_string(impl_->options.port) + ": " + ec.message());
  }
  impl_->port = impl_->server.get_local_endpoint(ec).port();
  impl_->server.start_accept(ec);
  if (ec) throw std::runtime_error("WebSocket: cannot accept: " + ec.message());
  impl_->running = true;
}

std::uint16_t WsHub::port() const { return impl_->port; }

void WsHub::broadcast(const std::string& msg, bool droppable) {
  // Copy the handles: a close inside send_to may erase from the map.
  std::vector<Hdl> handles;
  handles.reserve(impl_->clients.size());
  for (const auto& [h, skipped] : impl_->clients) handles.push_back(h);
  for (const Hdl& h : handles) impl_->send_to(h, msg, droppable);
}

void WsHub::stop() {
  if (!impl_ || !impl_->running) return;
  impl_->running = false;
  std::error_code ec;
  impl_->server.stop_listening(ec);
  std::vector<Hdl> handles;
  for (const auto& [h, skipped] : impl_->clients) handles.push_back(h);
  for (const Hdl& h : handles) {
    Server::connection_ptr con = impl_->server.get_con_from_hdl(h, ec);
    if (con) con->close(websocketpp::close::status::going_away, "console stopping", ec);
  }
}

WsHub::Stats WsHub::stats() const {
  Stats s = impl_->stats;
  s.clients = impl_->clients.size();
  return s;
}

}  // namespace g2u::api
