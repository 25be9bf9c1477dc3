// The latency floor for scripts/bench-latency: a bare UDP relay, not the console. It answers each
// glove datagram with one SET_POSITION_TARGET_LOCAL_NED to the autopilot, and each LOCAL_POSITION_NED
// from the autopilot with one haptic datagram to the glove: what the console does on these two
// paths minus all of its work (decoding, the pipeline, the arbiter, recording, the WebSocket hub).
// One thread, blocking poll() on two sockets, no allocation per datagram.
//
// usage: g2u_udp_relay --mavlink PORT      (listens on 127.0.0.1:PORT like `g2u serve --uav
//        mavlink:udp://127.0.0.1:PORT`, and on a free glove port; prints the ports, then relays
//        until SIGTERM/SIGINT)
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "uav/mavlink/codec.hpp"
#include "uav/mavlink/messages.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

int bind_udp(std::uint16_t port, std::uint16_t& bound) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  bound = ntohs(a.sin_port);
  return fd;
}

/// The haptic level the console's default thresholds (1.5 / 2.5 / 3.5 m/s) give for a speed.
int level_for(float speed_m_s) {
  const float s = speed_m_s < 0 ? -speed_m_s : speed_m_s;
  return s >= 3.5f ? 3 : s >= 2.5f ? 2 : s >= 1.5f ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint16_t mav_port = 0;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--mavlink") == 0) mav_port = static_cast<std::uint16_t>(std::atoi(argv[i + 1]));
  }
  if (mav_port == 0) {
    std::fprintf(stderr, "usage: g2u_udp_relay --mavlink PORT\n");
    return 2;
  }
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::uint16_t glove_port = 0, mav_bound = 0;
  const int glove_fd = bind_udp(0, glove_port);
  const int mav_fd = bind_udp(mav_port, mav_bound);
  if (glove_fd < 0 || mav_fd < 0) {
    std::fprintf(stderr, "g2u_udp_relay: cannot bind: %s\n", std::strerror(errno));
    return 1;
  }
  std::printf("relay: listening glove=udp://127.0.0.1:%u mavlink=udp://127.0.0.1:%u\n", glove_port,
              mav_bound);
  std::fflush(stdout);

  using g2u::mavlink::kMaxFrameLen;
  g2u::mavlink::Encoder encoder(255, 190);
  g2u::mavlink::SetPositionTargetLocalNed sp;
  sp.coordinate_frame = g2u::mavlink::kFrameBodyNed;
  sp.type_mask = 1479;  // velocity and yaw rate
  sp.target_system = 1;
  sp.target_component = 1;
  std::array<std::uint8_t, kMaxFrameLen> out{};
  std::array<std::uint8_t, 2048> in{};
  std::array<char, 160> haptic{};
  sockaddr_in ap{}, glove{};
  socklen_t ap_len = 0, glove_len = 0;
  std::uint32_t frames = 0, seq = 0;
  int last_level = -1;
  std::array<pollfd, 2> fds{{{glove_fd, POLLIN, 0}, {mav_fd, POLLIN, 0}}};
  while (g_stop == 0) {
    if (::poll(fds.data(), fds.size(), 200) <= 0) continue;
    if ((fds[0].revents & POLLIN) != 0) {
      glove_len = sizeof glove;
      const ssize_t n =
          ::recvfrom(glove_fd, in.data(), in.size(), 0, reinterpret_cast<sockaddr*>(&glove), &glove_len);
      if (n > 0 && ap_len > 0) {
        // A setpoint that differs from the last one, so the harness can tell them apart.
        sp.vx_m_s = static_cast<float>(++frames % 1000) * 1e-3f;
        const std::size_t len = encoder.encode_into(sp, out);
        ::sendto(mav_fd, out.data(), len, 0, reinterpret_cast<sockaddr*>(&ap), ap_len);
      }
    }
    if ((fds[1].revents & POLLIN) != 0) {
      sockaddr_in from{};
      socklen_t from_len = sizeof from;
      const ssize_t n =
          ::recvfrom(mav_fd, in.data(), in.size(), 0, reinterpret_cast<sockaddr*>(&from), &from_len);
      if (n <= 0) continue;
      ap = from;
      ap_len = from_len;
      // LOCAL_POSITION_NED (id 32): vx is the float at payload offset 16. Its level, when it
      // changes, goes to the glove as one haptic datagram.
      const std::uint32_t id = in[7] | (in[8] << 8) | (in[9] << 16);
      if (in[0] != g2u::mavlink::kMagicV2 || id != g2u::mavlink::LocalPositionNed::kId || n < 10 + 20 ||
          glove_len == 0)
        continue;
      float vx = 0;
      std::memcpy(&vx, in.data() + 10 + 16, sizeof vx);
      const int level = level_for(vx);
      if (level == last_level) continue;
      last_level = level;
      const int len = std::snprintf(haptic.data(), haptic.size(),
                                    "{\"v\":1,\"type\":\"haptic\",\"seq\":%u,\"level\":%d,\"intensity\":0.5,"
                                    "\"pattern\":\"%s\",\"ttl_ms\":600}",
                                    ++seq, level, level > 0 ? "continuous" : "off");
      ::sendto(glove_fd, haptic.data(), static_cast<std::size_t>(len), 0, reinterpret_cast<sockaddr*>(&glove),
               glove_len);
    }
  }
  ::close(glove_fd);
  ::close(mav_fd);
  return 0;
}
