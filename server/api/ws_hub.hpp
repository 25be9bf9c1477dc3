// WebSocket hub: pushes JSON text messages to every connected dashboard on the console's event loop.
//
// websocketpp stays behind this header (it only compiles as C++17, see ws_hub.cpp). All calls are
// made on the thread that runs the io_context passed in; nothing here blocks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <asio/io_context.hpp>

#include "api/access_policy.hpp"

namespace g2u::api {

class WsHub {
 public:
  struct Options {
    std::string host = "127.0.0.1";  ///< address to bind
    std::uint16_t port = 0;          ///< 0 = any free port (see port() after start)
    /// Per-client bytes allowed to wait in the send buffer; above it state messages are skipped
    /// for that client (counted), so a client that never reads cannot grow memory or delay others.
    std::size_t max_buffered_bytes = 128 * 1024;
    /// A client that stays over the limit this many consecutive broadcasts is disconnected.
    int max_skipped_in_a_row = 90;
  };
  /// Decides whether an opening handshake is allowed (kind websocket, with its Host, Origin,
  /// Authorization and raw query). Returns an HTTP status: 0 to accept, else e.g. 401 or 403.
  using Authorizer = std::function<int(const AccessRequest& handshake)>;
  /// Called with each text message a client sends (the dashboard sends none today; kept for pings).
  using MessageHandler = std::function<void(const std::string&)>;

  struct Stats {
    std::size_t clients = 0;
    std::uint64_t messages_sent = 0;
    std::uint64_t messages_skipped = 0;  ///< not sent to a slow client
    std::uint64_t clients_dropped = 0;   ///< disconnected for never reading
    std::uint64_t handshakes_refused = 0;
  };

  WsHub(asio::io_context& io, Options options, Authorizer authorize);
  ~WsHub();
  WsHub(const WsHub&) = delete;
  WsHub& operator=(const WsHub&) = delete;

  /// Binds and starts accepting. Throws std::runtime_error naming the address on failure.
  void start();
  /// The bound port (valid after start()).
  std::uint16_t port() const;
  /// Sends msg to every client. `droppable` messages (state snapshots) are skipped for a client
  /// whose send buffer is over the limit; events are always queued.
  void broadcast(const std::string& msg, bool droppable);
  /// Stops accepting and closes every connection.
  void stop();
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace g2u::api
