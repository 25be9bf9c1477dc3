// Tests of the control mapping: axis shaping, signs, saturation, gesture steps, bad input.
#include "g2u/control_mapping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "g2u/reference_pose.hpp"

namespace g2u {
namespace {

HandPose attitude(double forward, double right, double yaw_left, bool ref = true) {
  HandPose p;
  p.reference_set = ref;
  p.tilt_forward_deg = forward;
  p.tilt_right_deg = right;
  p.yaw_left_deg = yaw_left;
  return p;
}

TEST(ControlMapping, ShapeHasDeadzoneExpoAndSaturation) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double angle;
    AxisShape axis;
    double out;
  };
  const Case cases[] = {
      {0, {5, 30, 0.0}, 0},        {5, {5, 30, 0.0}, 0},
      {-5, {5, 30, 0.0}, 0},       {17.5, {5, 30, 0.0}, 0.5},
      {-17.5, {5, 30, 0.0}, -0.5}, {30, {5, 30, 0.0}, 1},
      {80, {5, 30, 0.0}, 1},       {-80, {5, 30, 0.0}, -1},
      {17.5, {5, 30, 1.0}, 0.125}, {17.5, {5, 30, 0.3}, 0.7 * 0.5 + 0.3 * 0.125},
      {30, {5, 30, 0.3}, 1},       {nan, {5, 30, 0.3}, 0},
      {10, {10, 10, 0.0}, 0},      {10.1, {10, 10, 0.0}, 1},
  };
  for (const Case& c : cases) EXPECT_NEAR(ControlMapping::shape(c.angle, c.axis), c.out, 1e-12) << c.angle;
}

TEST(ControlMapping, SignsFollowTheMappingSemantics) {
  struct Case {
    const char* what;
    HandPose pose;
    double forward, right, yaw_rate;
    bool motion;
  };
  const Case cases[] = {
      {"fingertips down -> forward", attitude(30, 0, 0), 4, 0, 0, true},
      {"fingertips up -> backward", attitude(-30, 0, 0), -4, 0, 0, true},
      {"right side down -> right", attitude(0, 30, 0), 0, 4, 0, true},
      {"left side down -> left", attitude(0, -30, 0), 0, -4, 0, true},
      {"counter-clockwise -> yaw left (negative rate)", attitude(0, 0, 45), 0, 0, -45, true},
      {"clockwise -> yaw right (positive rate)", attitude(0, 0, -45), 0, 0, 45, true},
      {"inside every deadzone", attitude(4.9, -4.9, 7.9), 0, 0, 0, false},
      {"no reference pose", attitude(30, 30, 45, false), 0, 0, 0, false},
  };
  ControlMapping cm;
  for (const Case& c : cases) {
    const FlightIntent in = cm.update(c.pose);
    EXPECT_NEAR(in.forward_m_s, c.forward, 1e-12) << c.what;
    EXPECT_NEAR(in.right_m_s, c.right, 1e-12) << c.what;
    EXPECT_NEAR(in.yaw_rate_deg_s, c.yaw_rate, 1e-12) << c.what;
    EXPECT_EQ(in.motion_requested, c.motion) << c.what;
  }
}

TEST(ControlMapping, HorizontalSpeedNeverExceedsTheMaximum) {
  ControlMapping cm;
  for (double f = -90; f <= 90; f += 7.5) {
    for (double r = -90; r <= 90; r += 7.5) {
      const FlightIntent in = cm.update(attitude(f, r, 0));
      EXPECT_LE(std::hypot(in.forward_m_s, in.right_m_s), 4.0 + 1e-12);
      if (f > 5) {
        EXPECT_GT(in.forward_m_s, 0.0);  // direction kept
      }
    }
  }
  const FlightIntent diag = cm.update(attitude(30, 30, 0));
  EXPECT_NEAR(diag.forward_m_s, 4.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(diag.right_m_s, 4.0 / std::sqrt(2.0), 1e-12);
}

TEST(ControlMapping, GestureEventsBecomeStepsAndGripperActions) {
  struct Case {
    std::vector<GestureKind> kinds;
    double step;
    GripperAction gripper;
  };
  const Case cases[] = {{{}, 0, GripperAction::none},
                        {{GestureKind::altitude_up}, 0.5, GripperAction::none},
                        {{GestureKind::altitude_down}, -0.5, GripperAction::none},
                        {{GestureKind::gripper_close}, 0, GripperAction::close},
                        {{GestureKind::gripper_open, GestureKind::altitude_up}, 0.5, GripperAction::open}};
  ControlMapping cm;
  for (const Case& c : cases) {
    GestureEvents ev;
    for (GestureKind k : c.kinds) ev.push(k, 100);
    const FlightIntent in = cm.update(attitude(0, 0, 0, false), ev);  // events pass even on the ground
    EXPECT_DOUBLE_EQ(in.altitude_step_m, c.step);
    EXPECT_EQ(in.gripper, c.gripper);
    EXPECT_FALSE(in.motion_requested);
  }
}

TEST(ControlMapping, NonFiniteAttitudeGivesZeroAndIsCounted) {
  ControlMapping cm;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const HandPose& p : {attitude(nan, 0, 0), attitude(10, inf, 0), attitude(10, 0, -inf)}) {
    const FlightIntent in = cm.update(p);
    EXPECT_EQ(in.forward_m_s, 0.0);
    EXPECT_EQ(in.right_m_s, 0.0);
    EXPECT_EQ(in.yaw_rate_deg_s, 0.0);
    EXPECT_FALSE(in.motion_requested);
  }
  EXPECT_EQ(cm.state().rejected, 3u);
}

TEST(ControlMapping, DefaultDeadzonesAgreeWithFingerLock) {
  const ControlMappingParams cm;
  const ReferencePoseParams rp;
  EXPECT_EQ(cm.forward.deadzone_deg, rp.deadzone_tilt_deg);
  EXPECT_EQ(cm.right.deadzone_deg, rp.deadzone_tilt_deg);
  EXPECT_EQ(cm.yaw.deadzone_deg, rp.deadzone_yaw_deg);
}

}  // namespace
}  // namespace g2u
