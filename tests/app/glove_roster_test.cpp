// The glove roster: which glove is obeyed, the pinned address, intruders, rivals and other gloves.
#include "app/glove_roster.hpp"

#include <gtest/gtest.h>

namespace g2u::app {
namespace {

using V = GloveRoster::Verdict;
constexpr TimeUs kMs = 1000;
constexpr TimeUs kIdleUs = 60'000 * kMs;  // session.end_silence_ms

SafetyArbiterParams arbiter() {
  SafetyArbiterParams p;
  p.stale_after_ms = 250;
  return p;
}

TEST(GloveRoster, FirstGloveHeardIsObeyedUnlessOneIsConfigured) {
  GloveRoster any;
  EXPECT_EQ(any.on_frame("g1", "10.0.0.2:5000", 1 * kMs, arbiter(), kIdleUs, false), V::obey);
  EXPECT_EQ(any.on_frame("g2", "10.0.0.3:5000", 2 * kMs, arbiter(), kIdleUs, false), V::other);
  EXPECT_EQ(any.obeyed_id(), "g1");

  GloveRoster configured("g2");
  EXPECT_EQ(configured.on_frame("g1", "10.0.0.2:5000", 1 * kMs, arbiter(), kIdleUs, false), V::other);
  EXPECT_EQ(configured.on_frame("g2", "10.0.0.3:5000", 2 * kMs, arbiter(), kIdleUs, false), V::obey);
  EXPECT_EQ(configured.pinned(), "10.0.0.3:5000");
}

TEST(GloveRoster, FreshnessIsTheArbitersRule) {
  GloveRoster r;
  EXPECT_FALSE(r.fresh(0, arbiter())) << "no frame yet: stale";
  r.on_frame("g1", "a:1", 1'000 * kMs, arbiter(), kIdleUs, false);
  EXPECT_TRUE(r.fresh(1'250 * kMs, arbiter())) << "exactly stale_after_ms old is still fresh";
  EXPECT_FALSE(r.fresh(1'251 * kMs, arbiter()));
  EXPECT_EQ(r.fresh(1'100 * kMs, arbiter()), SafetyArbiter::glove_fresh(1'000 * kMs, 1'100 * kMs, arbiter()));
}

TEST(GloveRoster, SecondAddressWhileThePinnedGloveStreamsIsAnIntruder) {
  GloveRoster r;
  r.on_frame("g1", "a:1", 0, arbiter(), kIdleUs, false);
  EXPECT_EQ(r.on_frame("g1", "b:2", 10 * kMs, arbiter(), kIdleUs, false), V::intruder);
  EXPECT_EQ(r.intruder_frames(), 1u);
  EXPECT_NE(r.intruder_message().find("also streams from b:2"), std::string::npos);
  EXPECT_NE(r.intruder_message().find("obeys a:1"), std::string::npos);
  EXPECT_EQ(r.pinned(), "a:1");
  // The intruder alarm clears after its quiet time, checked on the tick.
  EXPECT_FALSE(r.on_tick(10 * kMs + GloveRoster::kIntruderForgetUs));
  EXPECT_TRUE(r.on_tick(10 * kMs + GloveRoster::kIntruderForgetUs + 1));
  EXPECT_FALSE(r.on_tick(20 * kMs + GloveRoster::kIntruderForgetUs)) << "reported once";
}

TEST(GloveRoster, NewAddressTakesThePinOnceThePinnedGloveIsStale) {
  GloveRoster r;
  r.on_frame("g1", "a:1", 0, arbiter(), kIdleUs, false);
  // Silent for 400 ms (stale), then the glove reboots with a new port: obeyed there.
  EXPECT_EQ(r.on_frame("g1", "a:7", 400 * kMs, arbiter(), kIdleUs, true), V::obey);
  EXPECT_EQ(r.pinned(), "a:7");
  EXPECT_EQ(r.take_repin_note(), "glove g1 now obeyed at a:7 (was a:1, silent 400 ms)");
  EXPECT_EQ(r.take_repin_note(), "") << "said once";
}

TEST(GloveRoster, RivalNeedsResetPoseOrAnIdleVehicle) {
  GloveRoster r;
  r.on_frame("g1", "a:1", 0, arbiter(), kIdleUs, true);
  ASSERT_EQ(r.on_frame("g1", "b:2", 10 * kMs, arbiter(), kIdleUs, true), V::intruder);  // b is a rival
  // The pinned glove goes silent: the rival is still not obeyed while the vehicle flies.
  EXPECT_EQ(r.on_frame("g1", "b:2", 1'000 * kMs, arbiter(), kIdleUs, true), V::intruder);
  // Reset pose while the pinned glove is stale: the rival's next frame takes the pin.
  r.on_reset_pose(1'100 * kMs, arbiter());
  EXPECT_EQ(r.on_frame("g1", "b:2", 1'200 * kMs, arbiter(), kIdleUs, true), V::obey);
  EXPECT_EQ(r.pinned(), "b:2");

  GloveRoster idle;
  idle.on_frame("g1", "a:1", 0, arbiter(), kIdleUs, false);
  idle.on_frame("g1", "b:2", 10 * kMs, arbiter(), kIdleUs, false);
  EXPECT_EQ(idle.on_frame("g1", "b:2", kIdleUs, arbiter(), kIdleUs, false), V::intruder) << "not yet idle";
  EXPECT_EQ(idle.on_frame("g1", "b:2", kIdleUs + 1, arbiter(), kIdleUs, false), V::obey)
      << "silent longer than end_silence_ms on the ground";
}

TEST(GloveRoster, ResetPoseWhileThePinnedGloveStreamsChangesNothing) {
  GloveRoster r;
  r.on_frame("g1", "a:1", 0, arbiter(), kIdleUs, true);
  r.on_frame("g1", "b:2", 10 * kMs, arbiter(), kIdleUs, true);
  r.on_reset_pose(20 * kMs, arbiter());  // a:1 is fresh: no re-pin requested
  r.on_frame("g1", "a:1", 30 * kMs, arbiter(), kIdleUs, true);
  EXPECT_EQ(r.on_frame("g1", "b:2", 1'000 * kMs, arbiter(), kIdleUs, true), V::intruder);
}

TEST(GloveRoster, OtherGlovesAreBoundedAndForgotten) {
  GloveRoster r;
  r.on_frame("obeyed", "a:1", 0, arbiter(), kIdleUs, false);
  for (std::size_t i = 0; i < GloveRoster::kMaxListed + 5; ++i) {
    EXPECT_EQ(r.on_frame("other" + std::to_string(i), "c:3", 1 * kMs, arbiter(), kIdleUs, false), V::other);
  }
  EXPECT_EQ(r.others().size(), GloveRoster::kMaxListed);
  EXPECT_EQ(r.others_unlisted_frames(), 5u);
  // A listed glove heard again stays listed (and refreshed); the rest are forgotten after 5 s.
  r.on_frame("other0", "c:3", 3'000 * kMs, arbiter(), kIdleUs, false);
  r.on_tick(1 * kMs + GloveRoster::kOtherForgetUs + 1);
  ASSERT_EQ(r.others().size(), 1u);
  EXPECT_EQ(r.others().begin()->first, "other0");
}

}  // namespace
}  // namespace g2u::app
