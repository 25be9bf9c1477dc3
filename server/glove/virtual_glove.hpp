// The virtual glove: a GloveModel on a real UDP socket, run by an asio::io_context owned by the
// caller (g2u glove-sim, or the console's own loop for `g2u serve --sim-glove`). Sends frames at
// a drift-free rate with optional network impairments (glove/net_model.hpp), plays haptic
// commands it receives.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "g2u_fw/haptic_player.hpp"
#include "glove/glove_model.hpp"
#include "glove/net_model.hpp"

namespace asio {
class io_context;
}

namespace g2u::glove {

struct VirtualGloveParams {
  GloveModelParams model{};
  std::string host = "127.0.0.1";  ///< console address (name or IPv4)
  std::uint16_t port = 9750;       ///< console glove port
  std::uint16_t local_port = 0;    ///< local UDP port (0 = any)
  double duration_s = 0.0;         ///< stop after this much motion time (0 = until stop())
  Impairments net{};
  std::FILE* out = stdout;   ///< haptic lines ("haptic level=2 ..."); nullptr = silent
  std::FILE* log = nullptr;  ///< optional log: "t_us <event>" lines
};

struct VirtualGloveStats {
  std::uint64_t frames = 0;      ///< frames generated
  std::uint64_t datagrams = 0;   ///< datagrams sent (duplicates included)
  std::uint64_t lost = 0;        ///< dropped by the loss impairments (i.i.d. and bursts)
  std::uint64_t burst_lost = 0;  ///< of which in Gilbert-Elliott loss bursts
  std::uint64_t bursts = 0;      ///< loss bursts begun
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t spikes = 0;       ///< wifi jitter profile: delay spikes (50-150 ms holds) begun
  std::uint64_t short_holds = 0;  ///< wifi jitter profile: short holds begun
  std::uint64_t held = 0;         ///< wifi jitter profile: datagrams that waited for a hold to end
  std::uint64_t skipped = 0;      ///< samples skipped because the process was > 1 s late
  std::uint64_t send_errors = 0;  ///< failed sends that were not fatal (e.g. nobody listening yet)
  std::uint64_t haptic_rx = 0;    ///< datagrams received
  std::uint64_t haptic_bad = 0;   ///< of which malformed
};

/// A haptic event as logged: glove time, what the player did, and the text line.
struct HapticLogEntry {
  std::uint64_t t_us = 0;
  fw::HapticEvent event{};
  std::string text;
};

class VirtualGlove {
 public:
  /// Throws std::invalid_argument when p.net is not usable at the rate (glove::validate's message).
  VirtualGlove(asio::io_context& io, const VirtualGloveParams& p, const SyntheticImuParams& imu,
               std::shared_ptr<const HandMotion> motion);
  ~VirtualGlove();
  VirtualGlove(const VirtualGlove&) = delete;
  VirtualGlove& operator=(const VirtualGlove&) = delete;

  /// Resolves the target, opens the socket and schedules the first sample. Throws
  /// std::runtime_error with a user-facing message (unresolvable host, bind failure).
  void start();
  /// Stops sampling and closes the socket (idempotent); motors off.
  void stop();
  bool running() const;
  /// Called once from the io_context when the run ends (duration reached, stop() or a fatal error).
  void set_on_finished(std::function<void()> f);
  /// Non-empty when the run ended on a fatal error (e.g. network unreachable).
  const std::string& error() const;

  std::uint16_t local_port() const;
  const VirtualGloveStats& stats() const;
  const std::vector<HapticLogEntry>& haptic_log() const;
  /// Current motor drive (glove clock now).
  fw::MotorOutput motor() const;
  const GloveModel& model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace g2u::glove
