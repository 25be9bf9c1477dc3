// Pieces shared by the simulated autopilots: setpoint result names, message intervals, time advance.
#include "uav/sim/autopilot_facade.hpp"

#include <cmath>

namespace g2u::sim {
namespace {

constexpr TimeUs kMaxChunkUs = 500'000;  // below the vehicle's max_dt_s: no clamping

}  // namespace

const char* to_string(SetpointResult r) {
  switch (r) {
    case SetpointResult::accepted:
      return "accepted";
    case SetpointResult::rejected_frame:
      return "rejected_frame";
    case SetpointResult::rejected_mask:
      return "rejected_mask";
    case SetpointResult::rejected_value:
      return "rejected_value";
    case SetpointResult::ignored_mode:
      return "ignored_mode";
  }
  return "unknown";
}

TimeUs seconds_to_us(double s) { return static_cast<TimeUs>(std::llround(s * 1e6)); }

bool MessageIntervals::set(float id, float us) {
  if (!std::isfinite(id) || !std::isfinite(us) || id < 0 || us < -1) return false;
  const auto msg = static_cast<std::uint32_t>(id);
  const auto interval = static_cast<std::int32_t>(us);
  for (auto& e : entries_) {
    if (e.first == msg) {
      e.second = interval;
      return true;
    }
  }
  entries_.emplace_back(msg, interval);
  return true;
}

std::int32_t MessageIntervals::get(std::uint32_t msg_id) const {
  for (const auto& e : entries_) {
    if (e.first == msg_id) return e.second;
  }
  return 0;
}

bool advance_vehicle(Multicopter& v, TimeUs& now_us_state, TimeUs now_us) {
  if (now_us < now_us_state) return false;  // the vehicle never runs backwards
  for (TimeUs left = now_us - now_us_state; left > 0;) {
    const TimeUs chunk = left < kMaxChunkUs ? left : kMaxChunkUs;
    v.step(static_cast<double>(chunk) * 1e-6);
    left -= chunk;
  }
  now_us_state = now_us;
  return true;
}

}  // namespace g2u::sim
