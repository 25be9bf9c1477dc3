// Haptic policy: speed levels with hysteresis and minimum on-time, link-lost cue, refresh schedule.
#include "g2u/haptic_policy.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace g2u {

bool same_cue(const HapticCue& a, const HapticCue& b) {
  return a.level == b.level && a.intensity == b.intensity && a.pattern == b.pattern &&
         a.period_ms == b.period_ms && a.ttl_ms == b.ttl_ms;
}

BoundsCheck check_bounds(const GeofenceParams& fence, const Vec3& p) {
  BoundsCheck b;
  if (!fence.enabled || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return b;
  // Signed distances to each fence, + on the inside.
  const std::pair<double, const char*> sides[] = {{fence.max_ned_m.x - p.x, "north"},
                                                  {p.x - fence.min_ned_m.x, "south"},
                                                  {fence.max_ned_m.y - p.y, "east"},
                                                  {p.y - fence.min_ned_m.y, "west"},
                                                  {p.z - fence.min_ned_m.z, "ceiling"}};
  b.distance_m = sides[0].first;
  b.side = sides[0].second;
  for (const auto& [d, name] : sides) {
    if (d < b.distance_m) {
      b.distance_m = d;
      b.side = name;
    }
  }
  b.state = b.distance_m <= 0.0             ? BoundsState::outside
            : b.distance_m < fence.margin_m ? BoundsState::near
                                            : BoundsState::inside;
  return b;
}

HapticPolicy::HapticPolicy(const HapticPolicyParams& params) : params_(params) {}

HapticCue HapticPolicy::cue_of(int level) const {
  HapticCue c;
  if (level <= 0) return c;
  const HapticLevelCue& l = level >= kHapticBoundsLevel ? params_.bounds
                            : level == kHapticLinkLostLevel
                                ? params_.link_lost
                                : params_.levels[static_cast<std::size_t>(level - 1)];
  c.level = std::min(level, kHapticBoundsLevel);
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
  if (!d.link_lost) {
    d.bounds = check_bounds(params_.geofence, tel.pos_ned_m);
    // On the ground a fence is no danger (the warehouse's start is 2 m from its south side).
    if (tel.landed == LandedState::on_ground && d.bounds.state != BoundsState::off)
      d.bounds.state = BoundsState::inside;
  }
  const bool fenced = d.bounds.state == BoundsState::near || d.bounds.state == BoundsState::outside;
  d.cue = cue_of(d.link_lost ? kHapticLinkLostLevel : fenced ? kHapticBoundsLevel : state_.level);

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
