// Shared helpers for the simulator tests: building worlds, flying to a state with explicit time,
// and the decoded MAVLink inputs the autopilot facades take.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "uav/mavlink/messages.hpp"
#include "uav/sim/multicopter.hpp"

namespace g2u::sim::testing {

/// Steps m for seconds in slices of dt_s.
inline void run(Multicopter& m, double seconds, double dt_s = 0.02) {
  const long n = std::lround(seconds / dt_s);
  for (long i = 0; i < n; ++i) m.step(dt_s);
}

/// Arms, takes off to alt_m and waits until the hold has settled; the events are drained.
inline void fly_to_hover(Multicopter& m, double alt_m = 2.0) {
  ASSERT_EQ(m.arm(), Result::accepted);
  ASSERT_EQ(m.takeoff(alt_m), Result::accepted);
  run(m, alt_m / m.params().takeoff_climb_rate_m_s + 8.0);
  ASSERT_EQ(m.state().phase, Phase::in_air);
  m.take_events();
}

inline std::vector<SimEvent> of_kind(const std::vector<SimEvent>& ev, EventKind k) {
  std::vector<SimEvent> out;
  for (const SimEvent& e : ev) {
    if (e.kind == k) out.push_back(e);
  }
  return out;
}

inline World open_world() {
  World w;
  w.name = "test";
  return w;
}

/// A COMMAND_LONG with command id and params (what the facade receives).
inline mavlink::CommandLong cmd(std::uint16_t id, std::array<float, 7> p = {}) {
  mavlink::CommandLong c;
  c.command = id;
  c.param = p;
  return c;
}
/// A SET_POSITION_TARGET_LOCAL_NED's fields: frame, type_mask, velocity (m/s) and yaw rate (rad/s).
inline mavlink::PositionTargetFields target(std::uint8_t frame, std::uint16_t mask, float vx, float vy,
                                            float vz, float yaw_rate_rad_s) {
  mavlink::PositionTargetFields t;
  t.coordinate_frame = frame;
  t.type_mask = mask;
  t.vx_m_s = vx;
  t.vy_m_s = vy;
  t.vz_m_s = vz;
  t.yaw_rate_rad_s = yaw_rate_rad_s;
  return t;
}

}  // namespace g2u::sim::testing
