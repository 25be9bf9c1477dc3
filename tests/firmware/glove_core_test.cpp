// Tests of the glove core pieces: sampling scheduler, boot zero-offset, button debounce, battery
// hook, and the median filter in the firmware context (spikes never reach a frame).
#include "g2u_fw/glove_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string_view>

#include "g2u/frame_decoder.hpp"
#include "g2u_fw/sample_scheduler.hpp"

namespace g2u::fw {
namespace {

TEST(SampleScheduler, DeadlinesAreDriftFreeAndLateTicksSkipAhead) {
  SampleScheduler s({200.0, 2});
  s.start(1000);
  EXPECT_EQ(s.deadline_us(0), 1000u);
  EXPECT_EQ(s.deadline_us(1), 6000u);
  EXPECT_EQ(s.deadline_us(200000), 1000u + 1000000000u);  // no accumulated rounding
  SampleScheduler odd({300.0, 2});                        // 3333.33 us period
  odd.start(0);
  EXPECT_EQ(odd.deadline_us(3), 10000u);
  EXPECT_EQ(odd.deadline_us(300), 1000000u);

  struct Step {
    std::uint64_t now_us;
    bool due;
    std::uint64_t k;
    std::uint32_t skipped;
  } steps[] = {{1000, true, 0, 0},  {5999, false, 0, 0},  {6000, true, 1, 0},   {6500, false, 0, 0},
               {16500, true, 2, 0},  // two periods late: still in tolerance, no skip
               {17000, true, 3, 0}, {51000, true, 10, 6}, {52000, false, 0, 0}, {56000, true, 11, 0}};
  for (const Step& st : steps) {
    const SampleScheduler::Tick t = s.poll(st.now_us);
    EXPECT_EQ(t.due, st.due) << st.now_us;
    if (!st.due) continue;
    EXPECT_EQ(t.k, st.k) << st.now_us;
    EXPECT_EQ(t.skipped, st.skipped) << st.now_us;
  }
  EXPECT_EQ(s.state().missed, 6u);
}

std::array<ImuReading, kMaxImus> still_readings(double gyro_bias, double wobble_dps) {
  std::array<ImuReading, kMaxImus> r{};
  for (std::size_t s = 0; s < kMaxImus; ++s) {
    r[s].acc_g = {0.0, 0.0, 1.0};
    r[s].gyr_dps = {gyro_bias + static_cast<double>(s), -gyro_bias + wobble_dps, 0.5};
  }
  return r;
}

TEST(ZeroOffset, AveragesWhileStillThenCompensates) {
  ZeroOffset z({1.0, 2.0, 0.03, 3});
  const std::uint8_t mask = 0x0F;
  ZeroOffsetStatus st = ZeroOffsetStatus::collecting;
  for (int k = 0; k <= 200; ++k) {  // 1 s at 200 Hz with +-0.2 dps alternating noise
    st = z.update(static_cast<std::uint64_t>(k) * 5000, still_readings(1.5, k % 2 ? 0.2 : -0.2), mask);
    if (k < 200) {
      EXPECT_EQ(st, ZeroOffsetStatus::collecting) << k;
    }
  }
  EXPECT_EQ(st, ZeroOffsetStatus::calibrated);
  ImuReading r;
  r.gyr_dps = {1.5 + 2.0, -1.5, 0.5};
  z.apply(2, r);
  EXPECT_NEAR(r.gyr_dps[0], 0.0, 1e-9);
  EXPECT_NEAR(r.gyr_dps[1], 0.0, 0.01);  // the noise averages to ~0 (201 samples, odd count)
  EXPECT_NEAR(r.gyr_dps[2], 0.0, 1e-9);
}

TEST(ZeroOffset, RefusesAndSignalsWhenTheHandMoves) {
  ZeroOffset z({1.0, 2.0, 0.03, 3});
  const std::uint8_t mask = 0x01;
  int moving_signals = 0;
  ZeroOffsetStatus st = ZeroOffsetStatus::collecting;
  for (int k = 0; k < 2000 && st != ZeroOffsetStatus::failed; ++k) {
    // A 10 deg/s swing every 0.5 s: each window is spoiled before it completes.
    const double swing = (k % 100) == 99 ? 10.0 : 0.0;
    st = z.update(static_cast<std::uint64_t>(k) * 5000, still_readings(0.0, swing), mask);
    if (st == ZeroOffsetStatus::moving) ++moving_signals;
    EXPECT_NE(st, ZeroOffsetStatus::calibrated);
  }
  EXPECT_EQ(st, ZeroOffsetStatus::failed);
  EXPECT_EQ(moving_signals, 2);  // attempts 1 and 2 signal moving, the 3rd gives up
  ImuReading r;
  r.gyr_dps = {4.0, 5.0, 6.0};
  z.apply(0, r);
  EXPECT_EQ(r.gyr_dps[0], 4.0);  // nothing applied after failure

  // Tilt (acc change) counts as motion as well.
  ZeroOffset z2({1.0, 2.0, 0.03, 10});
  auto a = still_readings(0.0, 0.0);
  z2.update(0, a, mask);
  a[0].acc_g = {0.1, 0.0, 0.995};
  EXPECT_EQ(z2.update(5000, a, mask), ZeroOffsetStatus::moving);
}

TEST(Debouncer, ChangesOnlyAfterTheLevelHolds) {
  Debouncer d({20000});
  struct Step {
    std::uint64_t t_us;
    bool raw;
    bool want;
  } steps[] = {{0, false, false},   {1000, true, false},  {5000, false, false},  // bounce
               {6000, true, false}, {25999, true, false}, {26000, true, true},  {30000, false, true},
               {31000, true, true}, {60000, false, true}, {80000, false, false}};
  for (const Step& s : steps) EXPECT_EQ(d.update(s.raw, s.t_us), s.want) << s.t_us;
}

double fake_battery(void* ctx) {
  int* calls = static_cast<int*>(ctx);
  ++*calls;
  return *calls == 3 ? std::nan("") : 4.0 - 0.1 * *calls;
}

TEST(BatteryMonitor, ReadsAtItsPeriodAndForgetsOnFailure) {
  int calls = 0;
  BatteryMonitor b({1000000, 1.0});
  EXPECT_LT(b.update(0), 0.0);  // no hook: unknown
  b.set_hook({fake_battery, &calls});
  EXPECT_DOUBLE_EQ(b.update(0), 3.9);
  EXPECT_DOUBLE_EQ(b.update(999999), 3.9);
  EXPECT_EQ(calls, 1);
  EXPECT_DOUBLE_EQ(b.update(1000000), 3.8);
  EXPECT_LT(b.update(2000000), 0.0);  // failed read
  EXPECT_EQ(calls, 3);
  EXPECT_LT(b.update(2000001), 0.0);  // not retried before the period
  EXPECT_DOUBLE_EQ(b.update(3000000), 3.6);
}

// The core in the firmware context: a single-sample spike on any channel of a still hand never
// reaches a frame (median window 3), the gyro bias is removed after boot, the button reaches btn.
TEST(GloveCore, SpikesNeverReachAFrameAndBiasIsRemoved) {
  GloveCoreParams p;
  p.layout_mask = 0x0F;
  GloveCore core(p);
  g2u::FrameDecoder decoder;
  char buf[kMaxDatagramBytes];
  int frames_checked = 0;
  for (int k = 0; k < 600; ++k) {
    auto raw = still_readings(0.8, 0.0);
    for (auto& r : raw) {
      r.mag_uT = {0.0, 19.0, -45.0};
      r.has_mag = true;
    }
    if (k % 37 == 20) raw[static_cast<std::size_t>(k % 4)].acc_g[2] = 8.0;  // spikes
    if (k % 53 == 30) raw[static_cast<std::size_t>(k % 4)].gyr_dps[0] = -900.0;
    if (k % 41 == 10) raw[0].mag_uT[1] = 3000.0;
    const bool button = k >= 400 && k < 450;
    const SampleResult res =
        core.sample(static_cast<std::uint64_t>(k) * 5000, raw, 0x3F, button, buf, sizeof buf);
    ASSERT_GT(res.len, 0u);
    EXPECT_EQ(res.seq, static_cast<std::uint32_t>(k));
    g2u::GloveFrame f;
    ASSERT_EQ(decoder.decode(std::string_view(buf, res.len), f), g2u::RejectReason::none);
    EXPECT_EQ(f.present_mask, 0x0F);  // layout limits what is sent
    for (int s = 0; s < 4; ++s) {
      const auto& imu = f.imu[static_cast<std::size_t>(s)];
      EXPECT_NEAR(imu.acc_g.z, 1.0, 1e-9) << k;
      EXPECT_NEAR(imu.mag_uT.y, 19.0, 1e-9) << k;
      if (k >= 200) {
        EXPECT_NEAR(imu.gyr_deg_s.x, 0.0, 1e-9) << k;  // bias removed after 1 s still
      } else {
        EXPECT_NEAR(imu.gyr_deg_s.x, 0.8 + s, 1e-9) << k;
      }
    }
    EXPECT_EQ(f.btn, (k >= 404 && k < 454) ? 1u : 0u) << k;  // 20 ms = 4 samples of debounce
    ++frames_checked;
  }
  EXPECT_EQ(core.zero_status(), ZeroOffsetStatus::calibrated);
  EXPECT_EQ(frames_checked, 600);
}

TEST(GloveCore, MissingWristIsCountedAndSeqStaysContiguous) {
  GloveCore core;
  char buf[kMaxDatagramBytes];
  auto raw = still_readings(0.0, 0.0);
  EXPECT_GT(core.sample(0, raw, 0x0F, false, buf, sizeof buf).len, 0u);
  const SampleResult miss = core.sample(5000, raw, 0x0E, false, buf, sizeof buf);
  EXPECT_EQ(miss.len, 0u);
  EXPECT_EQ(miss.error, EncodeError::no_wrist);
  const SampleResult next = core.sample(10000, raw, 0x0F, false, buf, sizeof buf);
  EXPECT_EQ(next.seq, 1u);
  EXPECT_EQ(core.counters().encode_errors, 1u);
}

}  // namespace
}  // namespace g2u::fw
