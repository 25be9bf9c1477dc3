// The go/no-go checklist: which facts block, which only show.
#include "app/preflight.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace g2u::app {
namespace {

using uav::Check;

PreflightInputs ready() {
  PreflightInputs in;
  in.glove_fresh = true;
  in.glove_rate_hz = 200;
  in.glove_calibrated = true;
  in.reference_set = true;
  in.link_ok = true;
  in.link_detail = "ArduPilot sys 1";
  in.armed = false;
  in.battery_pct = 80;
  in.vehicle.prearm = {Check::ok, "pre-arm checks pass"};
  in.vehicle.estimator = {Check::ok, "EKF has a position"};
  in.vehicle.home = {Check::ok, "set"};
  in.vehicle.gps = {Check::ok, "3D fix"};
  return in;
}

const PreflightItem& item(const Preflight& p, const std::string& id) {
  for (const auto& i : p.items) {
    if (i.id == id) return i;
  }
  throw std::runtime_error("no item " + id);
}

TEST(Preflight, ReadyVehicleIsGoAndItemsComeInOrder) {
  const Preflight p = assess_preflight(ready());
  EXPECT_TRUE(p.go);
  const char* ids[] = {
      "glove_fresh", "glove_calibrated", "reference_set", "uav_link", "prearm", "estimator", "home",
      "gps",         "battery",          "armed"};
  ASSERT_EQ(p.items.size(), std::size(ids));
  for (std::size_t i = 0; i < std::size(ids); ++i) EXPECT_EQ(p.items[i].id, ids[i]);
  EXPECT_EQ(item(p, "armed").state, Check::unknown) << "disarmed does not block: it is the next step";
  EXPECT_EQ(p.first_failure(), nullptr);
}

TEST(Preflight, EachFailingFactBlocksWithItsReason) {
  struct Row {
    const char* id;
    void (*breaks)(PreflightInputs&);
    const char* detail;
  };
  const Row rows[] = {
      {"glove_fresh", [](PreflightInputs& in) { in.glove_fresh = false; }, "no fresh glove frames"},
      {"reference_set", [](PreflightInputs& in) { in.reference_set = false; },
       "press Reset pose with the hand in its neutral pose"},
      {"uav_link", [](PreflightInputs& in) { in.link_ok = false; }, "no telemetry from the UAV"},
      {"prearm",
       [](PreflightInputs& in) {
         in.vehicle.prearm = {Check::fail, "PreArm: Need Position Estimate"};
       },
       "PreArm: Need Position Estimate"},
      {"home",
       [](PreflightInputs& in) {
         in.vehicle.home = {Check::fail, "no home position yet"};
       },
       "no home position yet"},
      {"battery", [](PreflightInputs& in) { in.battery_pct = 19; }, "19 % (below 20 %)"},
  };
  for (const Row& r : rows) {
    PreflightInputs in = ready();
    r.breaks(in);
    const Preflight p = assess_preflight(in);
    EXPECT_FALSE(p.go) << r.id;
    ASSERT_NE(p.first_failure(), nullptr) << r.id;
    EXPECT_EQ(p.first_failure()->id, r.id);
    EXPECT_EQ(p.first_failure()->detail, r.detail);
  }
}

TEST(Preflight, UnknownAndNotApplicableDoNotBlock) {
  PreflightInputs in = ready();
  in.glove_calibrated = false;
  in.battery_pct = std::nan("");
  in.vehicle.prearm = {Check::unknown, "not reported (SYS_STATUS)"};
  in.vehicle.gps = {Check::na, "no GPS on the vehicle"};
  const Preflight p = assess_preflight(in);
  EXPECT_TRUE(p.go);
  EXPECT_EQ(item(p, "glove_calibrated").state, Check::unknown);
  EXPECT_EQ(item(p, "battery").detail, "not reported");
  EXPECT_EQ(item(p, "gps").state, Check::na);
}

}  // namespace
}  // namespace g2u::app
