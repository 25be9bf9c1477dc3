// Haptic policy: speed levels with hysteresis and minimum on-time, link-lost cue, refresh schedule.
#include "g2u/haptic_policy.hpp"

#include <cmath>

namespace g2u {

bool same_cue(const HapticCue& a, const HapticCue& b) {
  return a.level == b.level && a.intensity == b.intensity && a.pattern == b.pattern &&
         a.period_ms == b.period_ms && a.ttl_ms == b.ttl_ms;
}

HapticPolicy::HapticPolicy(const HapticPolicyParams& params) : params_(params) {}

HapticCue HapticPolicy::cue_of(int level) const {
  HapticCue c;
  if (level <= 0) return c;
  const HapticLevelCue& l =
      level >= kHapticLinkLostLevel ? params_.link_lost : params_.levels[static_cast<std::size_t>(level - 1)];
  c.level = level >= kHapticLinkLostLevel ? kHapticLinkLostLevel : level;
  c.intensity = clamp(l.intensity, 0.0, 1.0);
  c.pattern = l.pattern;
  c.period_ms = l.period_ms;
  c.ttl_ms = params_.ttl_ms;
  return c;
}

int HapticPolicy::next_level(double v, TimeUs now_us) const {
  int level = state_.level;
  while (level < kHapticSpeedLevels && v >= params_.thresholds_m_s[static_cast<std::size_t>(level)]) ++level;
  if (level > state_.level) return level;  // rising: at once
  const bool held = static_cast<double>(now_us - state_.level_since_us) >= params_.min_on_ms * 1000.0;
  if (!held) return level;
  while (level > 0 &&
         v < params_.thresholds_m_s[static_cast<std::size_t>(level - 1)] - params_.hysteresis_m_s)
    --level;
  return level;
}

HapticDecision HapticPolicy::update(const Telemetry& tel, TimeUs now_us) {
  HapticDecision d;
  d.link_lost = !tel.link_ok || static_cast<double>(now_us - tel.now_us) > params_.link_timeout_ms * 1000.0;
  if (d.link_lost) {
    state_.level = 0;  // speed unknown; levels restart when the link returns
    state_.level_since_us = now_us;
  } else {
    const double v = tel.ground_speed_m_s();
    if (!std::isfinite(v)) {
      ++state_.rejected;
    } else {
      const int level = next_level(v, now_us);
      if (level != state_.level) {
        state_.level = level;
        state_.level_since_us = now_us;
      }
    }
  }
  d.speed_level = state_.level;
  d.cue = cue_of(d.link_lost ? kHapticLinkLostLevel : state_.level);

  const bool changed = state_.have_sent ? !same_cue(d.cue, state_.last_sent) : d.cue.level > 0;
  const bool refresh_due = state_.have_sent && d.cue.level > 0 &&
                           static_cast<double>(now_us - state_.last_send_us) >= 0.5 * params_.ttl_ms * 1000.0;
  d.send = changed || refresh_due;
  if (d.send) {
    state_.have_sent = true;
    state_.last_sent = d.cue;
    state_.last_send_us = now_us;
  }
  return d;
}

}  // namespace g2u
