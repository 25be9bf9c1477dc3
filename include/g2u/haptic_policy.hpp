// Haptic policy: graded speed warnings and the UAV-link-lost cue, with hysteresis, minimum on-time
// and the refresh schedule that keeps the glove's motors running only while the console is alive.
//
// Levels from the horizontal ground speed (Telemetry::ground_speed_m_s):
//   level k (1..3) is entered as soon as speed >= thresholds_m_s[k-1] (rising is immediate);
//   the level falls to the highest k with speed >= thresholds_m_s[k-1] - hysteresis_m_s, but only
//   once the current level has been on for min_on_ms.
// Default cues: 1 = pulse 0.4 every 500 ms, 2 = pulse 0.7 every 250 ms, 3 = continuous 1.0.
// UAV link lost (link_ok false or telemetry older than link_timeout_ms) overrides the speed levels
// with level 4 (kHapticLinkLostLevel), a fast pulse 1.0 every 100 ms, distinct from level 3's
// continuous buzz. The geofence (GeofenceParams: the simulator's world bounds) comes next: within
// margin_m of a side or the ceiling, or outside, level 5 (kHapticBoundsLevel), a pulse 1.0 every
// 200 ms, overrides the speed levels (the link-lost cue overrides it); a UAV on the ground
// (Telemetry::landed on_ground) is never near a fence. Every cue carries ttl_ms (600): the
// app must send when `send` is true, which is when the cue changes and, for a cue other than off, whenever
// ttl_ms / 2 has passed since the last send, so the glove never times out a live cue and stops within ttl_ms
// of a dead console.
#pragma once

#include <array>
#include <cstdint>

#include "g2u/types.hpp"

namespace g2u {

inline constexpr int kHapticSpeedLevels = 3;
inline constexpr int kHapticLinkLostLevel = 4;
inline constexpr int kHapticBoundsLevel = 5;

/// A box the UAV must stay in, in the local NED frame the telemetry uses (the simulator's world
/// bounds, docs/worlds.md). Its sides and its ceiling (-min_ned_m.z) are fences; the ground
/// (max_ned_m.z) is not: a landed UAV is not near a fence.
struct GeofenceParams {
  bool enabled = false;
  Vec3 min_ned_m;  ///< min corner (z: minus the ceiling height)
  Vec3 max_ned_m;  ///< max corner
  /// Nearer than this to a side or the ceiling is "near", m. Default 1.5 m: 0.4 s at the speed
  /// warnings' top level (3.5 m/s), and clear of the warehouse's start 2 m from its south side.
  double margin_m = 1.5;
};

/// Where the UAV is against the geofence.
enum class BoundsState : std::uint8_t {
  off,      ///< no geofence, or no finite position
  inside,   ///< more than margin_m from every side and the ceiling, or on the ground
  near,     ///< inside, within margin_m of a side or the ceiling
  outside,  ///< on or beyond a side or the ceiling (the simulator stops a UAV on its fence)
};
inline const char* to_string(BoundsState s) {
  switch (s) {
    case BoundsState::off:
      return "off";
    case BoundsState::inside:
      return "inside";
    case BoundsState::near:
      return "near";
    case BoundsState::outside:
      return "outside";
  }
  return "off";
}

/// The UAV's place against a geofence, and the fence nearest to it. Pure.
struct BoundsCheck {
  BoundsState state = BoundsState::off;
  double distance_m = 0.0;  ///< to the nearest side or the ceiling: + inside, - outside
  const char* side = "";    ///< "north", "south", "east", "west" or "ceiling"
};
BoundsCheck check_bounds(const GeofenceParams& fence, const Vec3& pos_ned_m);

/// How one level feels.
struct HapticLevelCue {
  double intensity = 0.0;  ///< 0..1
  HapticPattern pattern = HapticPattern::off;
  std::uint32_t period_ms = 0;  ///< pulse period (0 for continuous)
};

struct HapticPolicyParams {
  /// Speed thresholds of levels 1..3, m/s, increasing. Default 1.5, 2.5, 3.5 m/s.
  std::array<double, kHapticSpeedLevels> thresholds_m_s{1.5, 2.5, 3.5};
  /// A level is left only below its threshold minus this, m/s. Default 0.2 m/s.
  double hysteresis_m_s = 0.2;
  /// A level stays on at least this long before falling, ms. Default 300 ms.
  double min_on_ms = 300.0;
  /// Time to live of every cue on the glove, ms. Default 600 ms.
  std::uint32_t ttl_ms = 600;
  /// Telemetry older than this means the UAV link is lost, ms. Default 1500 ms.
  double link_timeout_ms = 1500.0;
  /// Cues of levels 1..3. Defaults in the file comment.
  std::array<HapticLevelCue, kHapticSpeedLevels> levels{{{0.4, HapticPattern::pulse, 500},
                                                         {0.7, HapticPattern::pulse, 250},
                                                         {1.0, HapticPattern::continuous, 0}}};
  /// Cue of level 4, UAV link lost. Default pulse 1.0 every 100 ms.
  HapticLevelCue link_lost{1.0, HapticPattern::pulse, 100};
  /// The geofence (off unless set: g2u serve sets the simulator's world bounds).
  GeofenceParams geofence;
  /// Cue of level 5, near or beyond the geofence. Default pulse 1.0 every 200 ms.
  HapticLevelCue bounds{1.0, HapticPattern::pulse, 200};
};

struct HapticDecision {
  HapticCue cue;           ///< what the glove should be doing now
  bool send = false;       ///< send cue to the glove now (changed, or refresh due)
  int speed_level = 0;     ///< 0..3 from the speed alone (kept while the link is lost: 0)
  bool link_lost = false;  ///< the cue is the link-lost cue
  BoundsCheck bounds;      ///< the UAV against the geofence (off while the link is lost)
};

struct HapticPolicyState {
  int level = 0;              ///< current speed level 0..3
  TimeUs level_since_us = 0;  ///< console time the current level began
  bool have_sent = false;
  HapticCue last_sent;  ///< the last cue the app was told to send
  TimeUs last_send_us = 0;
  std::uint64_t rejected = 0;  ///< telemetry with a non-finite speed (level kept)
};

class HapticPolicy {
 public:
  explicit HapticPolicy(const HapticPolicyParams& params = {});

  /// Call on every telemetry update and on a timer (>= 4 Hz so refreshes are timely).
  HapticDecision update(const Telemetry& telemetry, TimeUs now_us);

  const HapticPolicyParams& params() const { return params_; }
  void set_params(const HapticPolicyParams& params) { params_ = params; }
  const HapticPolicyState& state() const { return state_; }
  void set_state(const HapticPolicyState& state) { state_ = state; }
  void reset() { state_ = {}; }

  /// The cue of a level (0 off, 1..3 speed, 4 link lost, 5 geofence).
  HapticCue cue_of(int level) const;

 private:
  int next_level(double speed_m_s, TimeUs now_us) const;

  HapticPolicyParams params_;
  HapticPolicyState state_;
};

/// Field-wise equality of two cues.
bool same_cue(const HapticCue& a, const HapticCue& b);

}  // namespace g2u
