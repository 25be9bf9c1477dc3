// Tests of g2u::fw::MedianFilter / ImuMedianFilter against a brute-force sorted-window reference.
#include "g2u_fw/median_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>
#include <vector>

namespace {

using g2u::fw::ImuMedianFilter;
using g2u::fw::MedianFilter;

/// Median of the last 2n+1 values of `xs` up to index i (fewer during warm-up), by full sort.
double reference_median(const std::vector<double>& xs, std::size_t i, int n) {
  const std::size_t w = static_cast<std::size_t>(2 * n + 1);
  const std::size_t first = i + 1 >= w ? i + 1 - w : 0;
  std::vector<double> win(xs.begin() + static_cast<std::ptrdiff_t>(first),
                          xs.begin() + static_cast<std::ptrdiff_t>(i + 1));
  std::sort(win.begin(), win.end());
  const std::size_t c = win.size();
  return c % 2 == 1 ? win[c / 2] : 0.5 * (win[c / 2 - 1] + win[c / 2]);
}

TEST(MedianFilter, MatchesBruteForceOnRandomInput) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> uni(-100.0, 100.0);
  std::uniform_int_distribution<int> small(-3, 3);  // many ties
  for (int n : {0, 1, 2, 3, 5, 7}) {
    for (int trial = 0; trial < 2; ++trial) {
      std::vector<double> xs(500);
      for (auto& x : xs) x = trial == 0 ? uni(rng) : static_cast<double>(small(rng));
      MedianFilter<7> f(n);
      for (std::size_t i = 0; i < xs.size(); ++i) {
        ASSERT_DOUBLE_EQ(f.update(xs[i]), reference_median(xs, i, n))
            << "n=" << n << " trial=" << trial << " i=" << i;
      }
      EXPECT_EQ(f.count(), 2 * n + 1);
    }
  }
}

TEST(MedianFilter, HalfWidthClampedAndResetRestartsWarmUp) {
  struct Case {
    int requested;
    int expected;
  };
  for (const Case c : {Case{-4, 0}, Case{0, 0}, Case{3, 3}, Case{7, 7}, Case{9, 7}}) {
    MedianFilter<7> f(c.requested);
    EXPECT_EQ(f.half_width(), c.expected);
    EXPECT_EQ(f.window(), 2 * c.expected + 1);
  }
  MedianFilter<7> f(2);
  for (double x : {5.0, 5.0, 5.0, 5.0, 5.0}) f.update(x);
  f.reset();
  EXPECT_EQ(f.count(), 0);
  EXPECT_DOUBLE_EQ(f.update(-1.0), -1.0);  // no memory of the 5s after reset
  f.set_half_width(1);
  EXPECT_EQ(f.count(), 0);
  EXPECT_DOUBLE_EQ(f.update(2.0), 2.0);
}

// Once the window is full, a burst of up to n spike samples (any sign mix, any height) never
// reaches the output: the output stays within the range of the clean signal around it.
TEST(MedianFilter, SpikesNarrowerThanHalfWidthPlusOneNeverPass) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> base(-1.0, 1.0);
  std::uniform_real_distribution<double> spike(1e3, 1e6);
  std::bernoulli_distribution sign(0.5);
  for (int n : {1, 2, 4, 7}) {
    for (int width = 1; width <= n; ++width) {
      MedianFilter<7> f(n);
      std::vector<double> xs;
      // Warm-up with clean samples, then a spike burst every 3n+3 samples (bursts never overlap).
      for (int k = 0; k < 2 * n + 1; ++k) xs.push_back(base(rng));
      for (int rep = 0; rep < 40; ++rep) {
        for (int k = 0; k < width; ++k) xs.push_back(sign(rng) ? spike(rng) : -spike(rng));
        for (int k = 0; k < 2 * n + 3; ++k) xs.push_back(base(rng));
      }
      for (double x : xs) {
        const double y = f.update(x);
        ASSERT_LE(std::abs(y), 1.0) << "n=" << n << " width=" << width;
      }
    }
  }
}

// A burst of n+1 equal spikes does pass after the n-sample lag: the bound above is tight.
TEST(MedianFilter, SpikeOfWidthHalfWidthPlusOnePasses) {
  for (int n : {1, 3, 7}) {
    MedianFilter<7> f(n);
    for (int k = 0; k < 2 * n + 1; ++k) f.update(0.0);
    double max_out = 0.0;
    for (int k = 0; k < n + 1; ++k) max_out = std::max(max_out, f.update(50.0));
    for (int k = 0; k < 2 * n + 1; ++k) max_out = std::max(max_out, f.update(0.0));
    EXPECT_DOUBLE_EQ(max_out, 50.0) << "n=" << n;
  }
}

// The guarantee above holds only once the window is full: during warm-up the output is the median
// of what has arrived, so a spike as the very first sample comes straight through (documented).
TEST(MedianFilter, WarmUpIsMedianOfSamplesSoFar) {
  MedianFilter<7> f(2);
  EXPECT_DOUBLE_EQ(f.update(100.0), 100.0);
  EXPECT_DOUBLE_EQ(f.update(0.0), 50.0);
  EXPECT_DOUBLE_EQ(f.update(0.0), 0.0);
  EXPECT_EQ(f.count(), 3);
}

TEST(MedianFilter, StepIsDelayedByHalfWidth) {
  for (int n : {1, 2, 5}) {
    MedianFilter<7> f(n);
    for (int k = 0; k < 2 * n + 1; ++k) f.update(0.0);
    int first_high = -1;
    for (int k = 0; k < 3 * n + 3; ++k) {
      if (f.update(1.0) == 1.0 && first_high < 0) first_high = k;
    }
    EXPECT_EQ(first_high, n) << "n=" << n;  // the (n+1)-th high sample flips the median
  }
}

TEST(ImuMedianFilter, ChannelsAreIndependentAndMagOptional) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-10.0, 10.0);
  const int n = 2;
  ImuMedianFilter<7> imu(n);
  std::array<MedianFilter<7>, 9> ref;
  for (auto& r : ref) r.set_half_width(n);
  for (int i = 0; i < 200; ++i) {
    double acc[3], gyr[3], mag[3], expect[9];
    for (int c = 0; c < 3; ++c) {
      acc[c] = uni(rng);
      gyr[c] = uni(rng);
      mag[c] = uni(rng);
    }
    const bool with_mag = i % 4 != 3;  // mag missing on some frames: its channels keep their window
    for (int c = 0; c < 3; ++c) {
      expect[c] = ref[static_cast<std::size_t>(c)].update(acc[c]);
      expect[3 + c] = ref[static_cast<std::size_t>(3 + c)].update(gyr[c]);
      if (with_mag) expect[6 + c] = ref[static_cast<std::size_t>(6 + c)].update(mag[c]);
    }
    imu.update(acc, gyr, with_mag ? mag : nullptr);
    for (int c = 0; c < 3; ++c) {
      ASSERT_DOUBLE_EQ(acc[c], expect[c]);
      ASSERT_DOUBLE_EQ(gyr[c], expect[3 + c]);
      if (with_mag) {
        ASSERT_DOUBLE_EQ(mag[c], expect[6 + c]);
      }
    }
  }
  EXPECT_EQ(imu.half_width(), n);
}

}  // namespace
