// Public value types of the session store: start-up error, session description, recorded inputs.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "g2u/types.hpp"

namespace g2u::storage {

/// The database cannot be used (missing directory that cannot be created, read-only, corrupt,
/// locked by another console, newer schema). The message names the path and what to do.
struct StartupError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What a session is recorded with (written once, when the session begins).
struct SessionInfo {
  std::string glove_id;              ///< the obeyed glove
  std::string uav_link;              ///< "sim", "mavlink:udp://:14540", ...
  std::string config_json;           ///< snapshot of the console config (JSON text; "{}" when empty)
  std::string software_version;      ///< g2u version string
  std::int64_t started_unix_ms = 0;  ///< wall clock at the start, ms since 1970 (for display)
  TimeUs start_us = 0;               ///< console monotonic time at the start; series time is relative to it
  std::string notes;
  std::string start_state;  ///< SessionCore::save_state() at the start (bytes); empty: fresh
};

/// Pipeline INPUTS, replayed in recorded order.
enum class InputKind : std::uint8_t {
  glove_datagram = 0,  ///< raw UDP datagram bytes as received
  telemetry = 1,       ///< pack_telemetry() bytes
  tick = 2,            ///< the control tick (empty payload)
  operator_input = 3,  ///< operator action JSON, e.g. {"op":"reset_pose"}
};
inline constexpr int kInputKindCount = 4;
const char* to_string(InputKind k);

/// One recorded input, bit-identical to what was passed to Recorder::input().
struct InputRow {
  InputKind kind = InputKind::tick;
  TimeUs now_us = 0;
  std::string payload;
};

}  // namespace g2u::storage
