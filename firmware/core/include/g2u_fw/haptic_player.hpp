// Haptic pattern player: turns validated commands into a motor duty over time; ttl expiry and
// malformed commands switch the motors off. Time comes in as now_us (glove clock).
#pragma once

#include <cstddef>
#include <cstdint>

#include "g2u_fw/haptic_command.hpp"

namespace g2u::fw {

/// Why the motors are off.
enum class HapticOffReason : std::uint8_t { none = 0, boot, level_zero, ttl_expired, malformed };
const char* to_string(HapticOffReason r);

/// What the motor driver should do now.
struct MotorOutput {
  bool on = false;    ///< drive the motors
  double duty = 0.0;  ///< PWM duty 0..1 (0 when !on)
};

/// Result of feeding the player; `kind` says whether the shell should report something.
struct HapticEvent {
  enum class Kind : std::uint8_t {
    none,       ///< nothing happened
    started,    ///< motors switched on, or the pattern/level/intensity/period changed
    refreshed,  ///< same cue, ttl extended (not worth printing)
    stopped,    ///< motors switched off (see reason)
    rejected,   ///< a malformed command arrived while already off (see error)
    ignored     ///< an older or repeated seq while a cue is active
  };
  Kind kind = Kind::none;
  HapticCommand cue{};                             ///< the active cue after the event
  HapticOffReason reason = HapticOffReason::none;  ///< for stopped
  HapticDecodeResult decode{};                     ///< for stopped/rejected by a malformed command
};

/// Formats an event for a log line, e.g. "haptic level=2 pattern=pulse intensity=0.70 period_ms=250"
/// or "haptic off (ttl expired)" or "haptic off (malformed: out_of_range level)". Returns the
/// length (0 for kinds not worth a line: none, refreshed). Always NUL-terminates when cap > 0.
std::size_t format_haptic_event(const HapticEvent& e, char* out, std::size_t cap);

class HapticPlayer {
 public:
  struct State {
    bool active = false;           ///< a cue is playing
    HapticCommand cue{};           ///< the cue (valid when active)
    std::uint64_t expires_us = 0;  ///< glove time at which the cue stops without a refresh
    std::uint64_t phase_us = 0;    ///< pulse phase origin (kept across refreshes of the same cue)
    bool have_seq = false;
    std::uint32_t last_seq = 0;  ///< seq of the last accepted command
    HapticOffReason off_reason = HapticOffReason::boot;
  };

  /// A validated command received at now_us.
  HapticEvent on_command(const HapticCommand& c, std::uint64_t now_us);
  /// A datagram that failed to decode: motors off with the reason.
  HapticEvent on_malformed(const HapticDecodeResult& why, std::uint64_t now_us);
  /// Decodes then calls on_command or on_malformed.
  HapticEvent on_datagram(const char* data, std::size_t len, std::uint64_t now_us);
  /// Checks the ttl; call at least every few milliseconds (each sample does).
  HapticEvent update(std::uint64_t now_us);
  /// Motor drive at now_us (pulse: on during the first half of each period). Off once expired even
  /// if update() has not run yet.
  MotorOutput output(std::uint64_t now_us) const;

  const State& state() const { return state_; }
  void set_state(const State& s) { state_ = s; }
  void reset() { state_ = State{}; }

 private:
  HapticEvent stop(HapticOffReason reason);
  State state_{};
};

}  // namespace g2u::fw
