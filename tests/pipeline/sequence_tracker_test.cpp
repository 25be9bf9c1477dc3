// Tests of the sequence tracker: wrap-around at 2^32, gaps, duplicates, reordering, clock jumps, restarts.
#include "g2u/sequence_tracker.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace g2u {
void PrintTo(SeqClass c, std::ostream* os) { *os << to_string(c); }
}  // namespace g2u

namespace {

using g2u::SeqClass;
using g2u::SequenceTracker;
using g2u::SequenceTrackerParams;

struct Step {
  std::uint32_t seq;
  std::uint64_t t_us;
  SeqClass expected;
  bool accept;
  std::uint32_t lost;
  std::uint64_t dt_us;
};

void run_table(SequenceTracker& tr, const std::vector<Step>& steps) {
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& s = steps[i];
    const auto v = tr.update(s.seq, s.t_us);
    EXPECT_EQ(v.cls, s.expected) << "step " << i << " seq " << s.seq;
    EXPECT_EQ(v.accept, s.accept) << "step " << i;
    EXPECT_EQ(v.lost, s.lost) << "step " << i;
    EXPECT_EQ(v.dt_us, s.dt_us) << "step " << i;
  }
}

constexpr std::uint64_t kP = 10'000;  // 100 Hz frame period, us

TEST(SequenceTracker, InOrderGapDuplicateReordered) {
  SequenceTracker tr;
  run_table(tr, {
                    {100, 1'000'000, SeqClass::first, true, 0, 0},
                    {101, 1'000'000 + kP, SeqClass::in_order, true, 0, kP},
                    {104, 1'000'000 + 4 * kP, SeqClass::gap, true, 2, 3 * kP},
                    {104, 1'000'000 + 4 * kP, SeqClass::duplicate, false, 0, 0},
                    {102, 1'000'000 + 2 * kP, SeqClass::reordered, false, 0, 0},
                    {102, 1'000'000 + 2 * kP, SeqClass::duplicate, false, 0, 0},  // late copy of a late frame
                    {101, 1'000'000 + kP, SeqClass::duplicate, false, 0, 0},
                    {105, 1'000'000 + 5 * kP, SeqClass::in_order, true, 0, kP},
                });
  const auto& c = tr.counters();
  EXPECT_EQ(c.count(SeqClass::first), 1u);
  EXPECT_EQ(c.count(SeqClass::in_order), 2u);
  EXPECT_EQ(c.count(SeqClass::gap), 1u);
  EXPECT_EQ(c.count(SeqClass::duplicate), 3u);
  EXPECT_EQ(c.count(SeqClass::reordered), 1u);
  EXPECT_EQ(c.lost_frames, 2u);
  EXPECT_EQ(c.late_recovered, 1u);
}

TEST(SequenceTracker, WrapsAroundAt2To32) {
  SequenceTracker tr;
  const std::uint64_t t0 = 5'000'000;
  run_table(tr, {
                    {0xFFFFFFFEu, t0, SeqClass::first, true, 0, 0},
                    {0xFFFFFFFFu, t0 + kP, SeqClass::in_order, true, 0, kP},
                    {0u, t0 + 2 * kP, SeqClass::in_order, true, 0, kP},
                    {3u, t0 + 5 * kP, SeqClass::gap, true, 2, 3 * kP},
                    {0xFFFFFFFFu, t0 + kP, SeqClass::duplicate, false, 0, 0},
                    {1u, t0 + 3 * kP, SeqClass::reordered, false, 0, 0},
                    {4u, t0 + 6 * kP, SeqClass::in_order, true, 0, kP},
                });
  // Gap across the wrap.
  SequenceTracker tr2;
  run_table(tr2, {
                     {0xFFFFFFF0u, t0, SeqClass::first, true, 0, 0},
                     {0x00000005u, t0 + 21 * kP, SeqClass::gap, true, 20, 21 * kP},
                 });
}

TEST(SequenceTracker, ClockJumpWhileSeqConsecutive) {
  SequenceTracker tr;  // limit 1 s per seq step
  run_table(tr, {
                    {10, 2'000'000, SeqClass::first, true, 0, 0},
                    {11, 2'000'000 + kP, SeqClass::in_order, true, 0, kP},
                    {12, 1'500'000, SeqClass::clock_jump, true, 0, 0},      // backwards
                    {13, 1'500'000 + kP, SeqClass::in_order, true, 0, kP},  // new time base holds
                    {14, 1'510'000 + 1'000'000, SeqClass::in_order, true, 0, 1'000'000},  // exactly the limit
                    {15, 2'510'000 + 1'000'001, SeqClass::clock_jump, true, 0, 0},  // 1 us over the limit
                    {17, 3'510'001 + 2 * kP, SeqClass::gap, true, 1, 2 * kP},
                    {20, 3'530'001 + 3'500'000, SeqClass::clock_jump, true, 2, 0},  // 3.5 s over 3 steps
                });
  EXPECT_EQ(tr.counters().count(SeqClass::clock_jump), 3u);
  EXPECT_EQ(tr.counters().lost_frames, 3u);
  const auto v = tr.update(21, 7'030'001 + kP);
  EXPECT_FALSE(v.time_restart);
}

TEST(SequenceTracker, TimeRestartFlags) {
  SequenceTracker tr;
  EXPECT_TRUE(tr.update(1, 100).time_restart);   // first
  EXPECT_FALSE(tr.update(2, 200).time_restart);  // in order
  EXPECT_TRUE(tr.update(3, 50).time_restart);    // clock jump
  EXPECT_FALSE(tr.update(3, 50).accept);         // duplicate
}

TEST(SequenceTracker, GloveRebootNeedsConfirmationThenRestarts) {
  SequenceTracker tr;  // confirm 3
  std::uint64_t t = 50'000'000;
  std::uint32_t s = 5000;
  tr.update(s, t);
  for (int i = 0; i < 10; ++i) tr.update(++s, t += kP);
  // The glove reboots: seq 0 and a fresh clock. Two frames dropped, the third re-anchors.
  run_table(tr, {
                    {0, 1'200'000, SeqClass::reordered, false, 0, 0},
                    {1, 1'200'000 + kP, SeqClass::reordered, false, 0, 0},
                    {2, 1'200'000 + 2 * kP, SeqClass::restart, true, 0, 0},
                    {3, 1'200'000 + 3 * kP, SeqClass::in_order, true, 0, kP},
                });
  EXPECT_EQ(tr.counters().count(SeqClass::restart), 1u);
  EXPECT_EQ(tr.counters().lost_frames, 0u);
}

TEST(SequenceTracker, StrayOldDatagramsDoNotResetTheStream) {
  SequenceTracker tr;
  std::uint64_t t = 10'000'000;
  tr.update(1000, t);
  run_table(tr, {
                    {800, t - 200 * kP, SeqClass::reordered, false, 0, 0},  // far behind in seq
                    {1001, t + kP, SeqClass::in_order, true, 0, kP},
                    {900, t - 100 * kP, SeqClass::reordered, false, 0, 0},  // another stray, not a run
                    {901, t - 99 * kP, SeqClass::reordered, false, 0, 0},
                    {1002, t + 2 * kP, SeqClass::in_order, true, 0, kP},  // run broken by fresh frame
                    {902, t - 98 * kP, SeqClass::reordered, false, 0, 0},
                    {1003, t + 3 * kP, SeqClass::in_order, true, 0, kP},
                });
  EXPECT_EQ(tr.counters().count(SeqClass::restart), 0u);
}

TEST(SequenceTracker, HugeForwardJumpIsARestartNotAGap) {
  SequenceTrackerParams p;
  p.max_gap_frames = 1000;
  SequenceTracker tr(p);
  run_table(tr, {
                    {5, 100, SeqClass::first, true, 0, 0},
                    {1005, 100 + 1000 * kP, SeqClass::gap, true, 999, 1000 * kP},  // step 1000: a gap
                    {2006, 100 + 2001 * kP, SeqClass::restart, true, 0, 0},        // step 1001: restart
                    {2007, 100 + 2002 * kP, SeqClass::in_order, true, 0, kP},
                });
  EXPECT_EQ(tr.counters().lost_frames, 999u);
}

TEST(SequenceTracker, RateAndLossOverTheWindow) {
  SequenceTrackerParams p;
  p.rate_window_frames = 50;
  SequenceTracker tr(p);
  EXPECT_EQ(tr.frame_rate_hz(), 0.0);
  EXPECT_EQ(tr.loss_fraction(), 0.0);
  // 200 frames at 100 Hz, every 10th frame lost.
  std::uint32_t s = 0;
  std::uint64_t t = 0;
  for (int i = 0; i < 200; ++i) {
    ++s;
    t += kP;
    if (i % 10 == 5) continue;  // lost on the air
    tr.update(s, t);
  }
  EXPECT_NEAR(tr.frame_rate_hz(), 100.0, 1e-9);
  EXPECT_NEAR(tr.loss_fraction(), 0.1, 0.012);  // the window holds 49 intervals
  // Loss ends: after a full window of clean frames the fraction is zero again.
  for (int i = 0; i < 60; ++i) tr.update(++s, t += kP);
  EXPECT_DOUBLE_EQ(tr.loss_fraction(), 0.0);
  EXPECT_NEAR(tr.frame_rate_hz(), 100.0, 1e-9);
  // A clock jump restarts the window.
  tr.update(++s, 1);
  EXPECT_EQ(tr.frame_rate_hz(), 0.0);
  tr.update(++s, 1 + 20'000);
  EXPECT_NEAR(tr.frame_rate_hz(), 50.0, 1e-9);
}

TEST(SequenceTracker, StateRoundTripReproducesVerdicts) {
  SequenceTracker a;
  a.update(1, 0);
  a.update(2, kP);
  a.update(5, 4 * kP);
  SequenceTracker b;
  b.set_state(a.state());
  for (auto [seq, t] :
       std::vector<std::pair<std::uint32_t, std::uint64_t>>{{3, 2 * kP}, {3, 2 * kP}, {6, 5 * kP}}) {
    const auto va = a.update(seq, t);
    const auto vb = b.update(seq, t);
    EXPECT_EQ(va.cls, vb.cls);
    EXPECT_EQ(va.dt_us, vb.dt_us);
  }
  a.reset();
  EXPECT_EQ(a.update(9, 9).cls, SeqClass::first);
  EXPECT_EQ(a.counters().count(SeqClass::first), 1u);
  EXPECT_EQ(a.counters().lost_frames, 0u);
}

TEST(SeqClassNames, Stable) {
  EXPECT_STREQ(g2u::to_string(SeqClass::in_order), "in_order");
  EXPECT_STREQ(g2u::to_string(SeqClass::clock_jump), "clock_jump");
  EXPECT_STREQ(g2u::to_string(SeqClass::reordered), "reordered");
  EXPECT_STREQ(g2u::to_string(SeqClass::count), "unknown");
}

}  // namespace
