// System test: `g2u glove-sim` as a real process against a real UDP socket on loopback. One 10 s
// run at 200 Hz checks the rate, seq continuity, the loss and duplicate fractions, every datagram
// against the console's decoder, and haptic commands being played and expiring (its stdout).
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "g2u/frame_decoder.hpp"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

/// A child process with its stdout and stderr captured through pipes.
struct Child {
  pid_t pid = -1;
  int out_fd = -1;
  int err_fd = -1;
  std::string out, err;
  int exit_code = -1;

  static Child spawn(const std::vector<std::string>& args) {
    Child c;
    int out_pipe[2], err_pipe[2];
    if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) return c;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
    posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
    posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
    posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
    std::vector<char*> argv;
    std::string bin = G2U_BINARY;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&c.pid, bin.c_str(), &fa, nullptr, argv.data(), environ) != 0) c.pid = -1;
    posix_spawn_file_actions_destroy(&fa);
    close(out_pipe[1]);
    close(err_pipe[1]);
    c.out_fd = out_pipe[0];
    c.err_fd = err_pipe[0];
    fcntl(c.out_fd, F_SETFL, O_NONBLOCK);
    fcntl(c.err_fd, F_SETFL, O_NONBLOCK);
    return c;
  }

  void drain() {
    char buf[4096];
    for (int fd : {out_fd, err_fd}) {
      ssize_t n = 0;
      while ((n = read(fd, buf, sizeof buf)) > 0)
        (fd == out_fd ? out : err).append(buf, static_cast<std::size_t>(n));
    }
  }
  /// True once the child has exited (exit_code set).
  bool poll_exit() {
    drain();
    if (exit_code >= 0) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) != pid) return false;
    exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    drain();
    return true;
  }
  int wait(double timeout_s = 20.0) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (!poll_exit()) {
      if (Clock::now() > end) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        return -2;
      }
      usleep(10000);
    }
    close(out_fd);
    close(err_fd);
    return exit_code;
  }
};

Child run_sync(const std::vector<std::string>& args) {
  Child c = Child::spawn(args);
  c.wait();
  return c;
}

/// A UDP socket bound to 127.0.0.1 on an ephemeral port, playing the console.
struct Console {
  int fd = -1;
  std::uint16_t port = 0;
  sockaddr_in glove{};
  bool have_glove = false;

  Console() {
    fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
    int rcvbuf = 1 << 20;
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  }
  ~Console() { close(fd); }

  /// Receives one datagram within timeout_ms; empty when none.
  std::string receive(int timeout_ms) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return {};
    char buf[2048];
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = recvfrom(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n <= 0) return {};
    glove = from;
    have_glove = true;
    return std::string(buf, static_cast<std::size_t>(n));
  }
  void send(const std::string& s) {
    if (!have_glove) return;
    sendto(fd, s.data(), s.size(), 0, reinterpret_cast<const sockaddr*>(&glove), sizeof glove);
  }
};

struct Arrival {
  double t_s;  ///< console clock
  std::uint32_t seq;
  std::uint64_t t_us;
};

TEST(GloveSimProcess, StreamsAtRateWithConfiguredImpairmentsAndPlaysHaptics) {
  Console console;
  const double loss = 0.05, dup = 0.04;
  Child child = Child::spawn({"glove-sim", "--to", "127.0.0.1:" + std::to_string(console.port), "--scenario",
                              "tilts", "--rate", "200", "--duration", "10", "--seed", "7", "--loss",
                              std::to_string(loss), "--duplicate", std::to_string(dup)});
  ASSERT_GT(child.pid, 0);
  g2u::FrameDecoder decoder;
  std::vector<Arrival> arrivals;
  std::map<std::string, int> rejects;
  const auto t0 = Clock::now();
  bool sent_pulse = false, sent_bad = false, sent_refresh = false;
  while (true) {
    const std::string d = console.receive(50);
    const double now_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!d.empty()) {
      g2u::GloveFrame f;
      const g2u::RejectReason r = decoder.decode(d, f);
      if (r != g2u::RejectReason::none) {
        ++rejects[std::string(g2u::to_string(r)) + ": " + decoder.last_detail()];
      } else {
        arrivals.push_back({now_s, f.seq, f.t_us});
      }
    }
    // Haptics: a pulse cue with a 600 ms ttl at ~2 s that is left to expire; at ~5 s a continuous
    // cue refreshed once, then a malformed command that must switch it off at once.
    if (!sent_pulse && now_s > 2.0) {
      console.send(
          R"({"v":1,"type":"haptic","seq":17,"level":2,"intensity":0.7,"pattern":"pulse","period_ms":250,"ttl_ms":600})");
      sent_pulse = true;
    }
    if (!sent_refresh && now_s > 5.0) {
      console.send(
          R"({"v":1,"type":"haptic","seq":18,"level":3,"intensity":1.0,"pattern":"continuous","ttl_ms":2000})");
      console.send(
          R"({"v":1,"type":"haptic","seq":19,"level":3,"intensity":1.0,"pattern":"continuous","ttl_ms":2000})");
      sent_refresh = true;
    }
    if (!sent_bad && now_s > 5.5) {
      console.send(
          R"({"v":1,"type":"haptic","seq":20,"level":"3","intensity":1.0,"pattern":"continuous","ttl_ms":2000})");
      sent_bad = true;
    }
    if (child.poll_exit() && d.empty()) break;
    ASSERT_LT(now_s, 25.0) << "glove-sim did not finish";
  }
  ASSERT_EQ(child.wait(), 0) << child.err;

  // Every datagram is valid under the console's decoder.
  EXPECT_TRUE(rejects.empty()) << rejects.begin()->first;
  ASSERT_GT(arrivals.size(), 1500u);

  // seq continuity: seq = k for sample k, t_us exactly 5 ms apart, nothing outside [0, 2000).
  std::map<std::uint32_t, int> copies;
  for (const Arrival& a : arrivals) {
    ++copies[a.seq];
    EXPECT_EQ(a.t_us, 1000000u + 5000u * a.seq) << a.seq;
  }
  const std::uint32_t generated = 2000;  // 10 s at 200 Hz
  EXPECT_EQ(copies.rbegin()->first, generated - 1) << "last seq";
  EXPECT_LT(copies.begin()->first, 20u);
  std::size_t duplicates = 0;
  for (const auto& [seq, n] : copies) duplicates += static_cast<std::size_t>(n - 1);
  const double lost_frac = 1.0 - static_cast<double>(copies.size()) / generated;
  const double dup_frac = static_cast<double>(duplicates) / static_cast<double>(copies.size());
  EXPECT_NEAR(lost_frac, loss, 0.02) << "loss fraction";     // binomial sd 0.5 %
  EXPECT_NEAR(dup_frac, dup, 0.02) << "duplicate fraction";  // binomial sd 0.45 %
  // In order (no reordering requested): seq never decreases.
  for (std::size_t i = 1; i < arrivals.size(); ++i) EXPECT_GE(arrivals[i].seq, arrivals[i - 1].seq);

  // Rate within 1 % over the run: frames per second of console time, from first to last seq.
  const Arrival& first = arrivals.front();
  const Arrival& last = arrivals.back();
  const double rate = (last.seq - first.seq) / (last.t_s - first.t_s);
  EXPECT_NEAR(rate, 200.0, 2.0) << "measured over " << (last.t_s - first.t_s) << " s";
  std::printf("measured: rate %.3f Hz over %.2f s, lost %.4f, duplicated %.4f, %zu datagrams\n", rate,
              last.t_s - first.t_s, lost_frac, dup_frac, arrivals.size());

  // Haptics were played and expired, and the malformed command switched the motor off.
  const std::string& out = child.out;
  const auto pulse = out.find("haptic level=2 pattern=pulse intensity=0.70");
  const auto expired = out.find("haptic off (ttl expired)");
  const auto cont = out.find("haptic level=3 pattern=continuous intensity=1.00");
  const auto bad = out.find("haptic off (malformed: wrong_type level)");
  EXPECT_NE(pulse, std::string::npos) << out;
  EXPECT_NE(expired, std::string::npos) << out;
  EXPECT_NE(cont, std::string::npos) << out;
  EXPECT_NE(bad, std::string::npos) << out;
  EXPECT_LT(pulse, expired);
  EXPECT_LT(expired, cont);
  EXPECT_LT(cont, bad);
  // The refresh of the continuous cue is not a new "started" line.
  EXPECT_EQ(out.find("haptic level=3", cont + 1), std::string::npos) << out;
  EXPECT_NE(out.find("glove-sim: done frames=2000"), std::string::npos) << out;
}

TEST(GloveSimProcess, SameSeedSameBytes) {
  std::vector<std::string> runs[2];
  for (auto& r : runs) {
    Console console;
    Child child =
        Child::spawn({"glove-sim", "--to", "127.0.0.1:" + std::to_string(console.port), "--scenario", "grip",
                      "--duration", "0.5", "--seed", "3", "--fingers", "index,middle"});
    while (true) {
      const std::string d = console.receive(50);
      if (!d.empty()) r.push_back(d);
      if (child.poll_exit() && d.empty()) break;
    }
    ASSERT_EQ(child.wait(), 0) << child.err;
  }
  ASSERT_EQ(runs[0].size(), 100u);
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_NE(runs[0][5].find("\"index\""), std::string::npos);
  EXPECT_EQ(runs[0][5].find("\"thumb\""), std::string::npos);
}

TEST(GloveSimProcess, WifiProfileAndBurstsOverUdp) {
  Console console;
  Child child = Child::spawn({"glove-sim", "--to", "127.0.0.1:" + std::to_string(console.port), "--scenario",
                              "still", "--duration", "4", "--seed", "3", "--jitter-profile", "wifi",
                              "--burst-ms", "30", "--burst-every", "0.5"});
  ASSERT_GT(child.pid, 0);
  g2u::FrameDecoder decoder;
  std::vector<std::uint32_t> seqs;
  while (true) {
    const std::string d = console.receive(50);
    if (!d.empty()) {
      g2u::GloveFrame f;
      ASSERT_EQ(decoder.decode(d, f), g2u::RejectReason::none) << decoder.last_detail();
      seqs.push_back(f.seq);
    }
    if (child.poll_exit() && d.empty()) break;
  }
  ASSERT_EQ(child.wait(), 0) << child.err;
  EXPECT_NE(child.out.find("jitter=wifi"), std::string::npos) << child.out;
  // One radio queue: in order, no copies; what is missing is what the model dropped.
  for (std::size_t i = 1; i < seqs.size(); ++i) ASSERT_GT(seqs[i], seqs[i - 1]);
  unsigned long long frames = 0, datagrams = 0, lost = 0, bursts = 0, burst_lost = 0;
  const auto at = child.out.find("glove-sim: done");
  ASSERT_NE(at, std::string::npos) << child.out;
  ASSERT_EQ(std::sscanf(child.out.c_str() + at, "glove-sim: done frames=%llu datagrams=%llu lost=%llu",
                        &frames, &datagrams, &lost),
            3)
      << child.out;
  const auto b = child.out.find("bursts=", at);
  ASSERT_NE(b, std::string::npos);
  ASSERT_EQ(std::sscanf(child.out.c_str() + b, "bursts=%llu burst_lost=%llu", &bursts, &burst_lost), 2);
  EXPECT_EQ(frames, 800u);
  EXPECT_EQ(lost, burst_lost);
  EXPECT_GE(bursts, 2u) << child.out;  // mean 8 in 4 s
  // Datagrams still delayed by a hold when the run ends are not sent (at most a 150 ms spike's 30).
  EXPECT_LE(datagrams + lost, frames);
  EXPECT_GE(datagrams + lost + 40, frames);
  EXPECT_EQ(seqs.size(), datagrams);  // nothing is lost on loopback
}

TEST(GloveSimProcess, BadInputGivesAClearMessageAndNonZeroExit) {
  struct Case {
    std::vector<std::string> args;
    int code;
    std::string message;
  } cases[] = {
      {{"glove-sim", "--scenario", "still"}, 2, "--to HOST:PORT is required"},
      {{"glove-sim", "--to", "127.0.0.1"}, 2, "expected HOST:PORT"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--rate", "fast"}, 2, "--rate: expected a number"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--loss", "1.5"}, 2, "--loss"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--fingers", "thumb,pinky"}, 2, "unknown finger 'pinky'"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--bogus"}, 2, "unknown option '--bogus'"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--burst-ms", "40"},
       2,
       "--burst-ms and --burst-every go together"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--burst-ms", "2", "--burst-every", "5"},
       2,
       "--burst-ms: a burst lasts at least one frame period (5 ms at 200 Hz)"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--burst-ms", "40", "--burst-every", "0.01"},
       2,
       "--burst-every: the mean time"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--burst-ms", "-3", "--burst-every", "1"},
       2,
       "--burst-ms: expected a number"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--jitter-profile", "lte"},
       2,
       "--jitter-profile: expected none or wifi, got 'lte'"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--jitter-profile", "wifi", "--jitter-ms", "5"},
       2,
       "--jitter-ms and --jitter-profile wifi exclude each other"},
      {{"glove-sim", "--to", "127.0.0.1:9750", "--scenario", "nope"}, 1, "unknown scenario 'nope'"},
      {{"glove-sim", "--to", "no-such-host.invalid:9750", "--duration", "1"}, 1, "cannot resolve"},
  };
  for (const Case& c : cases) {
    const Child r = run_sync(c.args);
    EXPECT_EQ(r.exit_code, c.code) << c.args.back() << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  // A malformed scenario file names the line.
  const std::string path = ::testing::TempDir() + "/g2u_bad_scenario.json";
  std::ofstream(path) << "{\n  \"keyframes\": [\n    {\"t_s\": 0, \"pitch_deg\": }\n  ]\n}\n";
  const Child bad = run_sync({"glove-sim", "--to", "127.0.0.1:9750", "--scenario", path});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find(path + ":3:"), std::string::npos) << bad.err;
}

TEST(GloveSimProcess, ListsTheScenarios) {
  const Child r = run_sync({"glove-sim", "--list"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"still", "calibration", "tilts", "grip", "altitude-steps", "flight"}) {
    EXPECT_NE(r.out.find(std::string(name) + " "), std::string::npos) << name << "\n" << r.out;
  }
}

}  // namespace
