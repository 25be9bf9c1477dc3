// Tests of gesture recognition on synthetic finger sequences with noise, tremor and spikes.
#include "g2u/gestures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "g2u/finger_filter.hpp"
#include "g2u/reference_pose.hpp"
#include "pipeline/hand_synth.hpp"

namespace g2u {
namespace {

constexpr std::uint64_t kDtUs = 10'000;  // 100 Hz
constexpr int kIndex = 1, kMiddle = 2;

/// Piecewise-linear closure script of the index and middle fingers.
struct Script {
  std::vector<std::pair<double, double>> keys{{0.0, 0.05}};  // (t_s, closure)
  std::vector<GestureKind> expected;

  double now() const { return keys.back().first; }
  void to(double dt_s, double closure) { keys.emplace_back(now() + dt_s, closure); }
  void rest(double s) { to(s, 0.05); }
  void flick() {
    to(0.05, 0.85);
    to(0.1, 0.85);
    to(0.05, 0.05);
  }
  void up() {
    flick();
    expected.push_back(GestureKind::altitude_up);
    rest(1.2);
  }
  void down() {
    flick();
    rest(0.15);
    flick();
    expected.push_back(GestureKind::altitude_down);
    rest(1.2);
  }
  void grip(double hold_s = 1.5) {
    to(0.15, 0.9);
    to(hold_s, 0.9);
    to(0.15, 0.05);
    expected.push_back(GestureKind::gripper_close);
    expected.push_back(GestureKind::gripper_open);
    rest(1.2);
  }
  double at(double t) const {
    for (std::size_t k = 1; k < keys.size(); ++k) {
      if (t <= keys[k].first) {
        const auto [t0, c0] = keys[k - 1];
        const auto [t1, c1] = keys[k];
        return t1 > t0 ? c0 + (c1 - c0) * (t - t0) / (t1 - t0) : c1;
      }
    }
    return keys.back().second;
  }
};

/// Sensor-like disturbances added to the scripted closure (closure units; 70 deg = 1).
struct Disturbance {
  double noise_sigma = 0.0;  ///< white noise
  double tremor_amp = 0.0;   ///< 8-12 Hz oscillation amplitude
  double spike_prob = 0.0;   ///< per sample per finger: a one-sample jump to 0 or 1
};

class FingerSignal {
 public:
  FingerSignal(std::uint64_t seed, Disturbance d) : rng_(seed), d_(d) {
    std::uniform_real_distribution<double> hz(8.0, 12.0), ph(0.0, 2 * kPi);
    for (int f = 0; f < 2; ++f) {
      tremor_hz_[f] = hz(rng_);
      tremor_ph_[f] = ph(rng_);
    }
  }
  double sample(int f, double t_s, double clean) {
    double c = clean + d_.tremor_amp * std::sin(2 * kPi * tremor_hz_[f] * t_s + tremor_ph_[f]);
    c += d_.noise_sigma * normal_(rng_);
    if (uniform_(rng_) < d_.spike_prob) c = uniform_(rng_) < 0.5 ? 1.0 : 0.0;
    return clamp(c, 0.0, 1.0);
  }

 private:
  std::mt19937_64 rng_;
  Disturbance d_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double tremor_hz_[2]{}, tremor_ph_[2]{};
};

HandPose pose_at(std::uint64_t t_us, double index_closure, double middle_closure, bool lock = false) {
  HandPose p;
  p.t_us = t_us;
  p.reference_set = true;
  p.finger_lock = lock;
  for (int i : {kIndex, kMiddle}) p.fingers[i].present = true;
  p.fingers[kIndex].closure = index_closure;
  p.fingers[kMiddle].closure = middle_closure;
  p.fingers[kIndex].flex_deg = 70.0 * index_closure;
  p.fingers[kMiddle].flex_deg = 70.0 * middle_closure;
  return p;
}

std::vector<GestureEvent> run(const Script& s, Disturbance d, std::uint64_t seed) {
  Gestures g;
  FingerSignal sig(seed, d);
  std::vector<GestureEvent> events;
  const double end_s = s.now() + 1.0;
  for (std::uint64_t t = 0; static_cast<double>(t) * 1e-6 <= end_s; t += kDtUs) {
    const double ts = static_cast<double>(t) * 1e-6;
    const double lag = 0.01;  // the middle finger follows 10 ms late
    const HandPose p = pose_at(t, sig.sample(0, ts, s.at(ts)), sig.sample(1, ts, s.at(ts - lag)));
    for (const GestureEvent& e : g.update(p)) events.push_back(e);
  }
  return events;
}

std::string names(const std::vector<GestureKind>& kinds) {
  static const char* n[] = {"close", "open", "up", "down"};
  std::string out;
  for (GestureKind k : kinds) out += std::string(n[static_cast<int>(k)]) + " ";
  return out;
}

std::vector<GestureKind> kinds_of(const std::vector<GestureEvent>& events) {
  std::vector<GestureKind> k;
  for (const GestureEvent& e : events) k.push_back(e.kind);
  return k;
}

TEST(Gestures, EachIntendedGestureExactlyOnceWithNoiseTremorAndSpikes) {
  struct Case {
    const char* what;
    Disturbance d;
  };
  const Case cases[] = {{"clean", {0, 0, 0}},
                        {"noise", {0.03, 0, 0}},
                        {"tremor 8-12 Hz", {0.0, 0.04, 0}},
                        {"spikes", {0.0, 0, 0.01}},
                        {"all together", {0.03, 0.04, 0.01}}};
  for (const Case& c : cases) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      Script s;
      s.rest(1.0);
      std::mt19937_64 pick(seed);
      for (int k = 0; k < 24; ++k) {
        switch (pick() % 3) {
          case 0:
            s.up();
            break;
          case 1:
            s.down();
            break;
          default:
            s.grip(0.8 + 0.1 * static_cast<double>(pick() % 10));
            break;
        }
      }
      const auto events = run(s, c.d, seed * 7);
      EXPECT_EQ(names(kinds_of(events)), names(s.expected)) << c.what << " seed " << seed;
    }
  }
}

TEST(Gestures, TimingOfSingleDoubleAndGrip) {
  struct Case {
    const char* what;
    void (Script::*make)();
    GestureKind first;
    double min_s, max_s;
  };
  // Script starts with 1 s rest; the gesture starts there. Latency bounds from the parameters.
  const Case cases[] = {
      {"single flick: up after the double window", &Script::up, GestureKind::altitude_up, 1.2 + 0.4,
       1.2 + 0.5},
      {"double flick: down when the second reopens", &Script::down, GestureKind::altitude_down, 1.55, 1.65},
  };
  for (const Case& c : cases) {
    Script s;
    s.rest(1.0);
    (s.*c.make)();
    const auto events = run(s, {}, 1);
    ASSERT_EQ(events.size(), 1u) << c.what;
    EXPECT_EQ(events[0].kind, c.first) << c.what;
    const double t = static_cast<double>(events[0].t_us) * 1e-6;
    EXPECT_GE(t, c.min_s) << c.what;
    EXPECT_LE(t, c.max_s) << c.what;
  }
  Script s;
  s.rest(1.0);
  s.grip(1.0);
  const auto events = run(s, {}, 1);
  ASSERT_EQ(events.size(), 2u);
  // Closed (>= 0.7) from about 1.11 s; close after 600 ms; open 300 ms after reopening below 0.35.
  EXPECT_NEAR(static_cast<double>(events[0].t_us) * 1e-6, 1.11 + 0.6, 0.05);
  EXPECT_NEAR(static_cast<double>(events[1].t_us) * 1e-6, 1.15 + 1.0 + 0.1 + 0.3, 0.05);
}

TEST(Gestures, AmbiguousClosuresGiveNothingOrOnlyTheGrip) {
  struct Case {
    const char* what;
    Script s;
    std::vector<GestureKind> expected;
  };
  std::vector<Case> cases;
  {
    Script s;  // closed about 500 ms: too long for a flick, too short for a grip
    s.rest(1.0);
    s.to(0.05, 0.85);
    s.to(0.4, 0.85);
    s.to(0.05, 0.05);
    s.rest(1.5);
    cases.push_back({"half-second closure", s, {}});
  }
  {
    Script s;  // a partial closure to 0.5: never reaches the flick or grip levels
    s.rest(1.0);
    s.to(0.1, 0.5);
    s.to(0.1, 0.5);
    s.to(0.1, 0.05);
    s.rest(1.5);
    cases.push_back({"partial closure", s, {}});
  }
  {
    Script s;  // a flick followed at once by a grip: the pending flick is dropped, the grip counts
    s.rest(1.0);
    s.flick();
    s.rest(0.15);
    s.to(0.1, 0.9);
    s.to(1.0, 0.9);
    s.to(0.1, 0.05);
    s.rest(1.5);
    cases.push_back({"flick then grip", s, {GestureKind::gripper_close, GestureKind::gripper_open}});
  }
  {
    Script s;  // a quick flick with no rest before it (right after reopening from a grip)
    s.rest(1.0);
    s.to(0.1, 0.9);
    s.to(1.0, 0.9);
    s.to(0.1, 0.05);
    s.rest(0.1);
    s.flick();
    s.rest(1.5);
    cases.push_back({"flick without rest", s, {GestureKind::gripper_close, GestureKind::gripper_open}});
  }
  for (const Case& c : cases) EXPECT_EQ(names(kinds_of(run(c.s, {}, 3))), names(c.expected)) << c.what;
}

TEST(Gestures, NothingUnderFingerLockAndFullHoldAfterRelease) {
  Gestures g;
  std::vector<GestureEvent> events;
  // 0-1 s open; 1-3 s fist held with the lock engaged until 2.0 s; flicks under the lock at 3-4 s.
  for (std::uint64_t t = 0; t <= 5'000'000u; t += kDtUs) {
    const double ts = static_cast<double>(t) * 1e-6;
    double c = (ts >= 1.0 && ts < 3.0) ? 0.9 : 0.05;
    if (ts >= 3.3 && std::fmod(ts, 0.5) < 0.15) c = 0.9;  // flicks
    const bool lock = ts < 2.0 || (ts >= 3.0 && ts < 5.0);
    for (const GestureEvent& e : g.update(pose_at(t, c, c, lock))) events.push_back(e);
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, GestureKind::gripper_close);
  EXPECT_GE(events[0].t_us, 2'000'000u + 600'000u);  // the hold counts from the release of the lock
  EXPECT_GT(g.state().suppressed, 0u);
  EXPECT_TRUE(g.state().gripper_closed);  // opening happened under the lock: not reported yet
}

TEST(Gestures, MissingFingerStartsOver) {
  Gestures g;
  int n = 0;
  for (std::uint64_t t = 0; t <= 3'000'000u; t += kDtUs) {
    HandPose p = pose_at(t, 0.9, 0.9);
    if (t % 500'000u == 0) p.fingers[kMiddle].present = false;  // drops out every 0.5 s
    n += static_cast<int>(g.update(p).count);
  }
  EXPECT_EQ(n, 0);
  EXPECT_EQ(g.state().absent, 7u);
}

// Ten minutes of attitude flight at 100 Hz with the fingers wiggling +-15 deg in the open range,
// tremor, noise and spikes: no gesture at all, even with Finger Lock forced off.
TEST(Gestures, TenMinutesOfFingerWiggleGiveNoEvent) {
  Gestures g;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> hz(0.2, 2.0), ph(0, 2 * kPi);
  double f[2][3], p[2][3];
  for (auto& row : f)
    for (double& v : row) v = hz(rng);
  for (auto& row : p)
    for (double& v : row) v = ph(rng);
  FingerSignal sig(12, {0.02, 0.04, 0.002});
  int events = 0;
  for (std::uint64_t t = 0; t < 600'000'000u; t += kDtUs) {
    const double ts = static_cast<double>(t) * 1e-6;
    double c[2];
    for (int k = 0; k < 2; ++k) {
      const double w = std::sin(2 * kPi * f[k][0] * ts + p[k][0]) +
                       0.6 * std::sin(2 * kPi * f[k][1] * ts + p[k][1]) +
                       0.4 * std::sin(2 * kPi * f[k][2] * ts + p[k][2]);
      c[k] = sig.sample(k, ts, (10.0 + 15.0 * w / 2.0) / 70.0);  // 10 +- 15 deg
    }
    events += static_cast<int>(g.update(pose_at(t, c[0], c[1])).count);
  }
  EXPECT_EQ(events, 0);
}

// The same through the finger filter and the reference pose, with the wrist moving.
TEST(Gestures, TenMinutesThroughFilterAndReferencePoseGiveNoEvent) {
  test::GloveSynth synth(21, test::SynthNoise{0.5, 0.01, {}, 0.03});
  FingerFilter ff;
  ReferencePose rp;
  rp.set_reference(Quat{});
  Gestures g;
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> hz(0.2, 1.5), ph(0, 2 * kPi);
  double f[5], p[5];
  for (int k = 0; k < 5; ++k) {
    f[k] = hz(rng);
    p[k] = ph(rng);
  }
  int events = 0, locked = 0;
  for (std::uint64_t t = 0; t < 600'000'000u; t += kDtUs) {
    const double ts = static_cast<double>(t) * 1e-6;
    test::HandTruth h;
    // Flying (tilted) about half of the time, neutral with wiggling fingers in between.
    const double flying = std::sin(2 * kPi * 0.05 * ts) > 0.0 ? 1.0 : 0.0;
    const double pitch = flying * 20 * std::sin(2 * kPi * f[0] * 0.3 * ts + p[0]);
    const double roll = flying * 20 * std::sin(2 * kPi * f[1] * 0.3 * ts + p[1]);
    h.wrist_q = from_euler({roll * kDegToRad, pitch * kDegToRad, 0});
    for (int k = 0; k < 2; ++k) {
      const double w = 2 * kPi * f[2 + k];
      h.flex_deg[kIndex + k] = 10 + 15 * std::sin(w * ts + p[2 + k]);
      h.flex_rate_deg_s[kIndex + k] = 15 * w * std::cos(w * ts + p[2 + k]);
      h.flex_acc_deg_s2[kIndex + k] = -15 * w * w * std::sin(w * ts + p[2 + k]);
    }
    const GloveFrame frame = synth.frame(t, h, test::kIndexMiddle);
    ReferencePoseInput in;
    in.t_us = t;
    in.wrist_q = h.wrist_q;
    in.fingers = ff.update(frame);
    const HandPose pose = rp.update(in);
    locked += pose.finger_lock ? 1 : 0;
    events += static_cast<int>(g.update(pose).count);
  }
  EXPECT_EQ(events, 0);
  EXPECT_GT(locked, 10'000);           // the wrist did command motion
  EXPECT_LT(locked, 60'000 - 10'000);  // and the fingers were free a good part of the time
}

TEST(Gestures, LevelOfUsesEveryFingerOfTheMask) {
  HandPose p = pose_at(0, 0.9, 0.2);
  const unsigned both = finger_bit(ImuId::index) | finger_bit(ImuId::middle);
  EXPECT_EQ(Gestures::level_of(p, both, 0.3, 0.6), ClosureLevel::between);
  EXPECT_EQ(Gestures::level_of(p, finger_bit(ImuId::index), 0.3, 0.6), ClosureLevel::closed);
  EXPECT_EQ(Gestures::level_of(p, finger_bit(ImuId::middle), 0.3, 0.6), ClosureLevel::open);
  EXPECT_EQ(Gestures::level_of(p, finger_bit(ImuId::ring), 0.3, 0.6), ClosureLevel::unknown);
  EXPECT_EQ(Gestures::level_of(p, 0, 0.3, 0.6), ClosureLevel::unknown);
}

}  // namespace
}  // namespace g2u
