// When a recorded session begins and ends (docs/storage.md, "Sessions"). A session is bookkeeping:
// it never changes the flight; its start records the console's state as it is (the describe
// callback's SessionInfo carries SessionCore::save_state()).
//
// - The obeyed glove's first frame opens a session; after the operator's Stop, the stream opens a
//   new one only once the glove has paused (a long silence) or the operator starts one.
// - A glove silence longer than session.end_silence_ms ends the session, but never while the
//   vehicle is armed or in the air: a glove that comes back during the flight continues it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "g2u/types.hpp"
#include "storage/storage_types.hpp"
#include "uav/uav_link.hpp"

namespace g2u::storage {
class Recorder;
}

namespace g2u::app {

class SessionLifecycle {
 public:
  /// The session row for a session starting at now_us.
  using Describe = std::function<storage::SessionInfo(TimeUs now_us)>;
  /// A "session" event ({action: started|stopped, session_id, reason}) to broadcast and record.
  using EventSink = std::function<void(nlohmann::json fields, TimeUs now_us)>;

  SessionLifecycle(Describe describe, EventSink events);
  /// The recorder sessions are written to; none (recording off): every call is a no-op or a refusal.
  void attach(storage::Recorder* recorder) { recorder_ = recorder; }

  std::optional<std::int64_t> id() const;
  bool open() const { return id().has_value(); }

  /// The obeyed glove's accepted frame: opens a session unless one is open or the operator's
  /// Stop paused the automatic start.
  void on_glove_frame(TimeUs now_us);
  /// The control tick: ends the session after end_silence_us without a glove frame (none yet: no
  /// silence) unless the vehicle flies, and lets the glove open the next one.
  void on_tick(TimeUs now_us, std::optional<TimeUs> last_frame_us, TimeUs end_silence_us,
               bool vehicle_flying);

  /// POST /api/sessions/start. Refused ("not_recording", "session_running") with a message.
  uav::ActionResult start(TimeUs now_us);
  /// Ends the open session with a reason ("stop": the operator's; also pauses the automatic start).
  void stop(TimeUs now_us, const std::string& reason);

 private:
  void begin(TimeUs now_us);

  storage::Recorder* recorder_ = nullptr;
  Describe describe_;
  EventSink events_;
  bool auto_start_paused_ = false;
};

}  // namespace g2u::app
