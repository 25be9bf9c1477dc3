// Replays a recorded session through the SessionCore and compares what it produces with what was
// recorded (g2u replay, and the replay determinism tests).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "app/config.hpp"

namespace g2u::storage {
class SessionStore;
}

namespace g2u::app {

struct ReplayReport {
  std::size_t inputs = 0;  ///< recorded inputs fed
  std::size_t frames = 0, ticks = 0, telemetry = 0, operator_inputs = 0;
  std::size_t commands_recorded = 0, commands_replayed = 0;
  std::size_t haptics_recorded = 0, haptics_replayed = 0;
  std::size_t command_differences = 0, haptic_differences = 0;
  std::optional<std::string> first_difference;  ///< human description of the first mismatch
  bool identical() const {
    return !first_difference && commands_recorded == commands_replayed &&
           haptics_recorded == haptics_replayed;
  }
};

/// The config a session was recorded with (its snapshot: settings and calibration).
Config session_config(const storage::SessionStore& store, std::int64_t id);

/// Re-runs session `id`; progress(done, total) is called now and then. Throws std::runtime_error
/// when the session does not exist or an input cannot be read.
ReplayReport replay_session(const storage::SessionStore& store, std::int64_t id,
                            const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace g2u::app
