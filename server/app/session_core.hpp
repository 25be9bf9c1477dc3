// The console's deterministic core: the pipeline plus the latest telemetry, driven by exactly the
// inputs the recorder stores (glove frames, telemetry, control ticks, operator requests).
//
// The engine drives it live; `g2u replay` drives it from a recorded session. Both go through
// these four calls, so a replay reproduces the session's commands and haptic cues bit for bit.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app/config.hpp"
#include "g2u/pipeline.hpp"

namespace g2u::app {

class SessionCore {
 public:
  struct FrameStep {
    Pipeline::FrameOutput frame;
    std::optional<Pipeline::Decision> decision;  ///< set when the frame was used
  };
  struct TickStep {
    Pipeline::Decision decision;
    HapticDecision haptic;
  };

  explicit SessionCore(const Config& config);

  /// A decoded frame of the obeyed glove received at now_us. A glove clock that goes back by more
  /// than kGloveRebootUs (the glove rebooted: its clock and seq start over) is continued from where
  /// it was, so every stage timing by the glove clock (gestures, Finger Lock) goes on at once.
  FrameStep on_frame(const GloveFrame& frame, TimeUs now_us);
  static constexpr std::uint64_t kGloveRebootUs = 1'000'000;
  /// New telemetry (t.now_us is its console time): the haptic decision for it.
  HapticDecision on_telemetry(const Telemetry& t);
  /// The 50 Hz control tick: the command, and the haptic decision (the link-lost cue must keep
  /// being refreshed even when no telemetry arrives).
  TickStep on_tick(TimeUs now_us);
  /// An operator request as recorded: {"op":"reset_pose"|"hold"|"takeoff"(alt_m)|"config"(config)|
  /// "calibration"(calibration)}. Throws std::invalid_argument on a malformed request.
  void on_operator(const nlohmann::json& request, TimeUs now_us);

  /// Starts over with `config` (a new operator profile; never for a session boundary).
  void restart(const Config& config);

  /// Everything the core remembers between inputs (the pipeline's State and the latest
  /// telemetry) as bytes; the config is not in it (sessions record it beside). A session that
  /// starts mid-flight records this, and its replay starts from it: recording never resets the
  /// flight. The format is tied to this build (its layout and version are checked on load).
  std::string save_state() const;
  /// Restores save_state()'s bytes; false and `why` when they are from another build or damaged
  /// (nothing changed then).
  bool load_state(std::string_view bytes, std::string* why = nullptr);

  const Config& config() const { return config_; }
  Config& mutable_config() { return config_; }
  const Pipeline& pipeline() const { return pipeline_; }
  const Telemetry& telemetry() const { return telemetry_; }

 private:
  /// Glove clock continuity across reboots (saved with the state).
  struct GloveClock {
    bool started = false;
    std::uint64_t last_raw_us = 0;     ///< the glove's own t_us of the last frame
    std::uint64_t last_mapped_us = 0;  ///< what the pipeline saw for it
    std::int64_t offset_us = 0;        ///< mapped = raw + offset
  };

  Config config_;
  Pipeline pipeline_;
  Telemetry telemetry_;
  GloveClock clock_;
};

}  // namespace g2u::app
