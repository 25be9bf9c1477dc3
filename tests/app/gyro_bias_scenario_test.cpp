// The calibration solver's gyro-bias step on the virtual glove's datagrams: a resting hand passes
// it whether it trembles or not, and its bias agrees with the robust estimator's rest estimate.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "app/glove_frames.hpp"
#include "g2u/calibration_solvers.hpp"
#include "g2u/frame_decoder.hpp"
#include "g2u/robust_estimator.hpp"

namespace g2u {
namespace {

TEST(GyroBiasScenario, RestingHandPassesWithOrWithoutTremor) {
  struct Case {
    const char* scenario;
    double from_s, to_s;  // the still window
    bool constant_bias;   // false: the glove's boot zero-offset lands inside the window
    bool trembles;        // the scenario has tremor: the old raw std-dev rule refused it
  };
  // calibration.json: 0-5 s still (no tremor; the firmware's zero-offset is applied at ~1 s, so the
  // window mean mixes two biases); grip: level and still, 0.05 deg of tremor at 9 Hz and the wrist
  // bias a failed boot zero-offset leaves; tilts: same tremor, hand still for its first 3 s.
  const Case cases[] = {{"calibration", 0.0, 5.0, false, false},
                        {"grip", 0.5, 3.0, true, true},
                        {"tilts", 0.0, 3.0, true, true}};
  for (const Case& c : cases) {
    const double rate_hz = 200.0;
    const auto datagrams = test::scenario_datagrams(c.scenario, c.to_s, 1, rate_hz);
    FrameDecoder decoder;
    GloveFrame frame;
    std::vector<ImuSample> window;
    RobustEstimator robust;
    for (const auto& d : datagrams) {
      ASSERT_EQ(decoder.decode(d.bytes, frame), RejectReason::none);
      const ImuSample& w = frame.imu[0];
      robust.update(w, 1.0 / rate_hz);
      if (static_cast<double>(frame.t_us) * 1e-6 >= c.from_s) window.push_back(w);
    }
    GyroBiasParams p;
    p.sample_rate_hz = rate_hz;
    const auto r = solve_gyro_bias(window, p);
    ASSERT_TRUE(r.ok) << c.scenario << ": " << r.reason << ": " << r.detail;
    EXPECT_TRUE(robust.at_rest()) << c.scenario;
    if (c.constant_bias) {
      EXPECT_LT(norm(r.value - robust.bias_deg_s()), 0.15) << c.scenario;
    }
    // Raw std-dev rule (the old one): refuses the trembling hands.
    GyroBiasParams raw = p;
    raw.tremor_cutoff_hz = 0.0;
    const auto old_rule = solve_gyro_bias(window, raw);
    if (c.trembles) {
      EXPECT_EQ(old_rule.reason, "moving") << c.scenario;
    }
    std::printf("%-12s bias (%.2f %.2f %.2f) deg/s, quality %.2f, raw rule: %s\n", c.scenario, r.value.x,
                r.value.y, r.value.z, r.quality, old_rule.ok ? "ok" : old_rule.reason.c_str());
  }
}

}  // namespace
}  // namespace g2u
