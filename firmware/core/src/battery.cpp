// Battery monitor (see battery.hpp).
#include "g2u_fw/battery.hpp"

#include <cmath>

namespace g2u::fw {

double BatteryMonitor::update(std::uint64_t now_us) {
  if (hook_.read == nullptr) return state_.bat_v;
  const bool due = !state_.tried || now_us - state_.last_read_us >= params_.period_us;
  if (!due) return state_.bat_v;
  state_.tried = true;
  state_.last_read_us = now_us;
  const double v = hook_.read(hook_.ctx);
  if (!std::isfinite(v) || v < 0.0 || v > 10.0) {
    // A failed read makes the value unknown rather than keeping a stale voltage forever.
    state_.have = false;
    state_.bat_v = -1.0;
    return state_.bat_v;
  }
  const double a = params_.smoothing > 0.0 && params_.smoothing <= 1.0 ? params_.smoothing : 1.0;
  state_.bat_v = state_.have ? state_.bat_v + a * (v - state_.bat_v) : v;
  state_.have = true;
  return state_.bat_v;
}

}  // namespace g2u::fw
