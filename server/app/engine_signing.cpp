// The uav_signing alarm (an Engine member kept out of engine.cpp): raised while the MAVLink link
// ignores frames for their signature (unsigned, another key, an old timestamp), cleared 5 s after
// the last one. The counters themselves are in the snapshot (health.uav_link.signing).
#include <string>

#include "app/engine.hpp"

namespace g2u::app {

namespace {

constexpr TimeUs kCheckPeriodUs = 200'000;  // 5 Hz is enough for an alarm
constexpr TimeUs kClearAfterUs = 5'000'000;

/// What is being ignored, for the operator; changes only when a new reason first appears.
std::string signing_alarm_text(const uav::LinkSigning& s) {
  std::string reasons;
  auto add = [&reasons](std::uint64_t n, const char* what) {
    if (n > 0) reasons += (reasons.empty() ? "" : ", ") + std::string(what);
  };
  add(s.unsigned_rejected, "unsigned");
  add(s.bad_signature, "signed with another key");
  add(s.old_timestamp, "replayed or old timestamp");
  return "ignoring MAVLink frames (" + reasons +
         "): the vehicle must sign with the console's key (docs/mavlink.md, Signing)";
}

}  // namespace

void Engine::signing_tick(TimeUs now_us) {
  if (!options_.mavlink_signing.key || !uav_ || now_us - signing_checked_us_ < kCheckPeriodUs) return;
  signing_checked_us_ = now_us;
  const uav::LinkHealth h = uav_->health();
  if (!h.signing) return;
  const std::uint64_t rejected = h.signing->rejected();
  if (rejected > signing_rejected_seen_) {
    signing_rejected_seen_ = rejected;
    signing_rejected_us_ = now_us;
    raise_alarm("uav_signing", signing_alarm_text(*h.signing), now_us);
  } else if (alarms_.active("uav_signing") && now_us - signing_rejected_us_ >= kClearAfterUs) {
    clear_alarm("uav_signing", now_us);
  }
}

}  // namespace g2u::app
