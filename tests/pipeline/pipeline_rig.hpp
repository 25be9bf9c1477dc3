// Test helper: the whole g2u::Pipeline driven by a synthetic glove along a scripted hand motion,
// with explicit glove time (no clock, no sleeps): frames at a fixed rate, gaps where the script
// says, the 50 Hz control tick in between, a flying UAV whose telemetry is always fresh.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "g2u/pipeline.hpp"
#include "pipeline/hand_synth.hpp"

namespace g2u::test {

/// Attitude keyframe: the hand reaches (roll, pitch, yaw) deg at t_s, cosine-eased from the previous.
struct Key {
  double t_s, roll_deg, pitch_deg, yaw_deg;
};

/// Hand-to-ENU attitude along keyframes (held after the last one).
inline Quat keyframed(const std::vector<Key>& keys, double t) {
  Key a = keys.front(), b = keys.front();
  for (const Key& k : keys) {
    if (k.t_s <= t)
      a = b = k;
    else {
      b = k;
      break;
    }
  }
  const double u =
      b.t_s > a.t_s ? 0.5 - 0.5 * std::cos(kPi * std::fmin(1.0, (t - a.t_s) / (b.t_s - a.t_s))) : 0.0;
  const auto mix = [u](double x, double y) { return (x + (y - x) * u) * kDegToRad; };
  return from_euler({mix(a.roll_deg, b.roll_deg), mix(a.pitch_deg, b.pitch_deg), mix(a.yaw_deg, b.yaw_deg)});
}

/// Physiological tremor: amp_deg about each hand axis, two close frequencies around 9 Hz.
inline Quat with_tremor(Quat q, double t, double amp_deg) {
  const auto osc = [t](double ph) {
    return 0.5 * (std::sin(2.0 * kPi * 9.0 * t + ph) + std::sin(2.0 * kPi * 10.3 * t + 2.0 * ph));
  };
  return normalized(q * from_rotation_vector(Vec3{osc(0.3), osc(1.7), osc(2.9)} * (amp_deg * kDegToRad)));
}

/// Rotation vector of a unit quaternion, rad.
inline Vec3 rotation_vector(Quat q) {
  if (q.w < 0.0) q = Quat{-q.w, -q.x, -q.y, -q.z};
  const Vec3 v{q.x, q.y, q.z};
  const double s = norm(v);
  if (s < 1e-15) return v * 2.0;
  return v * (2.0 * std::atan2(s, q.w) / s);
}

/// Raised-cosine finger bump (as hand_chain_test): 0 before t0, up over rise, held, down over fall.
struct Bump {
  double t0, rise, hold, fall, amp;
  void add(double t, double& v, double& rate) const {
    const double t1 = t0 + rise, t2 = t1 + hold, t3 = t2 + fall;
    if (t <= t0 || t >= t3) return;
    if (t < t1) {
      const double u = (t - t0) / rise;
      v += amp * (0.5 - 0.5 * std::cos(kPi * u));
      rate += amp * 0.5 * kPi * std::sin(kPi * u) / rise;
    } else if (t <= t2) {
      v += amp;
    } else {
      const double u = (t - t2) / fall;
      v += amp * (0.5 + 0.5 * std::cos(kPi * u));
      rate -= amp * 0.5 * kPi * std::sin(kPi * u) / fall;
    }
  }
};

/// One decision of the pipeline (after a frame or on a tick) and what the frame said.
struct RigRecord {
  std::uint64_t t_us = 0;  ///< glove time of this step (frame time, or tick time in a gap)
  bool frame = false;      ///< a frame was delivered (else: a control tick)
  FlightCommand command;
  bool reacquiring = false;  ///< Decision::reacquiring
  double tilt_right_deg = 0.0, tilt_forward_deg = 0.0, yaw_left_deg = 0.0;
  bool finger_lock = false;
  Quat wrist_q;  ///< estimate
  Quat truth_q;  ///< the hand
};

struct Rig {
  Pipeline p;
  GloveSynth synth;
  std::function<Quat(double)> truth;                ///< hand -> ENU at t (s)
  std::function<void(double, HandTruth&)> fingers;  ///< flex of index and middle
  std::function<void(double, GloveFrame&)> tamper;  ///< e.g. a gyro glitch
  std::function<bool(double)> silent;               ///< no frame arrives at t
  bool gap_frames_lost = true;  ///< in a gap the glove keeps counting seq (Wi-Fi loss) or stalls
  double lever_m = 0.08;        ///< wrist IMU from the wrist joint along hand x (linear acceleration)
  std::uint64_t dt_us = 5000;   ///< 200 Hz, the glove's default
  double reset_at_s = 1.0;      ///< Reset pose
  Telemetry tel;
  std::vector<RigRecord> log;

  explicit Rig(const PipelineParams& params, SynthNoise noise = {0.2, 0.003, {}, 0.03})
      : p(params), synth(7, noise) {
    tel.link_ok = true;
    tel.armed = true;
    tel.landed = LandedState::in_air;
    tel.pos_ned_m = {0.0, 0.0, -2.0};
  }

  HandTruth hand_at(double t) const {
    HandTruth h;
    const double dt = static_cast<double>(dt_us) * 1e-6;
    h.wrist_q = truth(t);
    // The gyro reads the rotation since the previous sample (exact strapdown).
    h.wrist_rate_deg_s = rotation_vector(conj(truth(t - dt)) * h.wrist_q) * (kRadToDeg / dt);
    const double e = 1e-3;
    const Vec3 r{lever_m, 0.0, 0.0};
    const Vec3 a_enu =
        (rotate(truth(t + e), r) - rotate(h.wrist_q, r) * 2.0 + rotate(truth(t - e), r)) / (e * e);
    h.lin_acc_hand_g = rotate(conj(h.wrist_q), a_enu) / kGravity_m_s2;
    for (int f : {1, 2}) h.flex_deg[f] = 5.0;
    if (fingers) fingers(t, h);
    return h;
  }

  void run(std::uint64_t from_us, std::uint64_t to_us) {
    for (std::uint64_t t = from_us; t < to_us; t += dt_us) {
      const double ts = static_cast<double>(t) * 1e-6;
      const auto now = static_cast<TimeUs>(t) + 3000;  // received 3 ms after the glove stamp
      tel.now_us = now;
      RigRecord r;
      r.t_us = t;
      r.truth_q = truth(ts);
      if (silent && silent(ts)) {
        if (gap_frames_lost) synth.frame(t, hand_at(ts), kIndexMiddle);  // sent, never received
        if (t % 20'000 != 0) continue;                                   // the 50 Hz tick
      } else {
        GloveFrame f = synth.frame(t, hand_at(ts), kIndexMiddle);
        if (tamper) tamper(ts, f);
        if (t == static_cast<std::uint64_t>(reset_at_s * 1e6)) p.apply({OperatorOp::reset_pose, 0.0}, now);
        const Pipeline::FrameOutput out = p.on_frame(f, now);
        r.frame = true;
        r.tilt_right_deg = out.pose.tilt_right_deg;
        r.tilt_forward_deg = out.pose.tilt_forward_deg;
        r.yaw_left_deg = out.pose.yaw_left_deg;
        r.finger_lock = out.pose.finger_lock;
        r.wrist_q = out.pose.wrist_q;
      }
      const Pipeline::Decision d = p.decide(tel, now + 500);
      r.command = d.command;
      r.reacquiring = d.reacquiring;
      log.push_back(r);
    }
  }
};

}  // namespace g2u::test
