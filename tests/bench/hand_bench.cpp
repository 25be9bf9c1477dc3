// Per-frame cost of the hand stages (finger filter, reference pose, gestures, mapping, arbiter, haptics).
#include <benchmark/benchmark.h>

#include <cmath>

#include "g2u/control_mapping.hpp"
#include "g2u/finger_filter.hpp"
#include "g2u/gestures.hpp"
#include "g2u/haptic_policy.hpp"
#include "g2u/reference_pose.hpp"
#include "g2u/safety_arbiter.hpp"

namespace g2u {
namespace {

GloveFrame frame_at(std::uint64_t t_us) {
  GloveFrame f;
  f.t_us = t_us;
  const double s = std::sin(static_cast<double>(t_us) * 1e-6 * 6.0);
  f.present_mask = 0b111111;  // wrist and all five fingers
  for (int i = 0; i < 3; ++i) {
    f.imu[i].acc_g = {0.1 * s + 0.01 * i, 0.02, 0.99};
    f.imu[i].gyr_deg_s = {0.3, 10.0 * s * i, -0.1};
  }
  for (int i = 3; i < kImuCount; ++i) f.imu[i] = f.imu[2];
  return f;
}

void BM_FingerFilter(benchmark::State& st) {
  FingerFilter ff;
  std::uint64_t t = 0;
  for (auto _ : st) benchmark::DoNotOptimize(ff.update(frame_at(t += 10'000)));
}
BENCHMARK(BM_FingerFilter);

void BM_HandChainPerFrame(benchmark::State& st) {
  FingerFilter ff;
  ReferencePose rp;
  rp.set_reference(Quat{});
  Gestures gs;
  ControlMapping cm;
  SafetyArbiter sa;
  HapticPolicy hp;
  Telemetry tel;
  tel.link_ok = true;
  tel.armed = true;
  tel.landed = LandedState::in_air;
  tel.pos_ned_m = {0, 0, -2};
  std::uint64_t t = 0;
  for (auto _ : st) {
    t += 10'000;
    const GloveFrame f = frame_at(t);
    ReferencePoseInput in;
    in.t_us = t;
    in.wrist_q = from_axis_angle({0, 1, 0}, 0.2 * std::sin(static_cast<double>(t) * 1e-6));
    in.fingers = ff.update(f);
    const HandPose pose = rp.update(in);
    const GestureEvents ev = gs.update(pose);
    SafetyInput si;
    si.has_intent = true;
    si.intent = cm.update(pose, ev);
    si.glove_t_us = t;
    si.frame_now_us = static_cast<TimeUs>(t);
    si.reference_set = true;
    tel.now_us = static_cast<TimeUs>(t);
    benchmark::DoNotOptimize(sa.update(si, tel, static_cast<TimeUs>(t)));
    benchmark::DoNotOptimize(hp.update(tel, static_cast<TimeUs>(t)));
  }
}
BENCHMARK(BM_HandChainPerFrame);

}  // namespace
}  // namespace g2u
