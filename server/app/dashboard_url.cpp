// Dashboard URLs and the browser launcher (dashboard_url.hpp).
#include "app/dashboard_url.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "api/access_policy.hpp"

extern char** environ;

namespace g2u::app {

namespace {

bool wildcard(const std::string& host) { return host.empty() || host == "0.0.0.0" || host == "::"; }

std::string url_of(const std::string& host, std::uint16_t port, const std::string& token) {
  const std::string h = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  std::string u = "http://" + h + ":" + std::to_string(port) + "/";
  if (!token.empty()) u += "?token=" + token;  // tokens are hex: nothing to escape
  return u;
}

}  // namespace

std::string dashboard_url(const std::string& host, std::uint16_t port, const std::string& token) {
  return url_of(wildcard(host) ? "127.0.0.1" : host, port, token);
}

std::vector<std::string> lan_addresses() {
  std::vector<std::string> out;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    if ((i->ifa_flags & IFF_UP) == 0 || (i->ifa_flags & IFF_LOOPBACK) != 0) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* a = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    if (::inet_ntop(AF_INET, &a->sin_addr, text, sizeof text) != nullptr) out.emplace_back(text);
  }
  ::freeifaddrs(list);
  return out;
}

std::vector<std::string> network_urls(const std::string& host, std::uint16_t port, const std::string& token,
                                      const std::vector<std::string>& lan) {
  std::vector<std::string> out;
  if (wildcard(host)) {
    for (const std::string& a : lan) out.push_back(url_of(a, port, token));
  } else if (!api::AccessPolicy::loopback_host(host.find(':') != std::string::npos ? "[" + host + "]"
                                                                                   : host)) {
    out.push_back(url_of(host, port, token));
  }
  return out;
}

std::string open_in_browser(const std::string& url, const std::string& opener) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);  // the console's Ctrl-C is not the browser's
  posix_spawnattr_setpgroup(&attr, 0);
  std::string arg0 = opener, arg1 = url;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, opener.c_str(), &actions, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc == ENOENT) return opener + " is not installed (Debian: xdg-utils)";
  if (rc != 0) return "cannot start " + opener + ": " + std::strerror(rc);
  // xdg-open hands the URL to the browser and exits; a thread reaps it so it leaves no zombie.
  std::thread([pid] { ::waitpid(pid, nullptr, 0); }).detach();
  return "";
}

}  // namespace g2u::app
