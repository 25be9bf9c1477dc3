// Session begin and end rules (session_lifecycle.hpp).
#include "app/session_lifecycle.hpp"

#include "storage/recorder.hpp"

namespace g2u::app {

SessionLifecycle::SessionLifecycle(Describe describe, EventSink events)
    : describe_(std::move(describe)), events_(std::move(events)) {}

std::optional<std::int64_t> SessionLifecycle::id() const {
  return recorder_ ? recorder_->session_id() : std::nullopt;
}

void SessionLifecycle::on_glove_frame(TimeUs now_us) {
  if (recorder_ && !open() && !auto_start_paused_) begin(now_us);
}

void SessionLifecycle::on_tick(TimeUs now_us, std::optional<TimeUs> last_frame_us, TimeUs end_silence_us,
                               bool vehicle_flying) {
  if (!recorder_ || !last_frame_us || now_us - *last_frame_us <= end_silence_us || vehicle_flying) return;
  if (open()) stop(now_us, "glove_silence");
  auto_start_paused_ = false;
}

uav::ActionResult SessionLifecycle::start(TimeUs now_us) {
  if (!recorder_) return {false, "not_recording", "this console does not record sessions (--no-record)"};
  if (open()) return {false, "session_running", "a session is already being recorded"};
  auto_start_paused_ = false;
  begin(now_us);
  return {true, "started", ""};
}

void SessionLifecycle::stop(TimeUs now_us, const std::string& reason) {
  if (!open()) return;
  const std::int64_t id = *recorder_->session_id();
  recorder_->end_session(now_us, reason);
  // After an operator's stop, the glove stream does not open a new session until it pauses.
  auto_start_paused_ = reason == "stop";
  events_({{"action", "stopped"}, {"session_id", id}, {"reason", reason}}, now_us);
}

void SessionLifecycle::begin(TimeUs now_us) {
  const std::int64_t id = recorder_->begin_session(describe_(now_us));
  events_({{"action", "started"}, {"session_id", id}}, now_us);
}

}  // namespace g2u::app
