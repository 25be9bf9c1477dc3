// Min/max downsampling: global extremes kept, time order kept, point budget respected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "storage/downsample.hpp"

namespace g2u::storage {
namespace {

TEST(Downsample, RandomSeriesKeepGlobalMinMaxOrderAndBudget) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + rng() % 5000;
    const std::size_t buckets = 1 + rng() % 300;
    std::vector<std::int64_t> t(n);
    std::int64_t now = static_cast<std::int64_t>(rng() % 1000);
    for (auto& x : t) x = (now += 1 + static_cast<std::int64_t>(rng() % 20000));  // irregular sampling
    std::vector<double> a(n), b(n);
    std::normal_distribution<double> g(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = g(rng) * (rng() % 100 == 0 ? 50.0 : 1.0);  // rare spikes
      b[i] = (rng() % 10 == 0) ? std::nan("") : std::sin(static_cast<double>(i) * 0.01) + g(rng);
    }
    const auto keep = minmax_rows(t, {&a, &b}, buckets);
    ASSERT_LE(keep.size(), n <= 2 * buckets ? n : 4 * buckets) << trial;
    ASSERT_TRUE(std::is_sorted(keep.begin(), keep.end()));
    ASSERT_TRUE(std::adjacent_find(keep.begin(), keep.end()) == keep.end());
    auto extreme = [&](const std::vector<double>& v, bool want_max) {
      double e = want_max ? -INFINITY : INFINITY;
      for (double x : v) {
        if (!std::isnan(x)) e = want_max ? std::max(e, x) : std::min(e, x);
      }
      return e;
    };
    std::vector<double> ka, kb;
    for (std::size_t i : keep) {
      ka.push_back(a[i]);
      kb.push_back(b[i]);
    }
    EXPECT_EQ(extreme(ka, true), extreme(a, true)) << trial;
    EXPECT_EQ(extreme(ka, false), extreme(a, false)) << trial;
    EXPECT_EQ(extreme(kb, true), extreme(b, true)) << trial;
    EXPECT_EQ(extreme(kb, false), extreme(b, false)) << trial;
  }
}

TEST(Downsample, EveryBucketKeepsItsOwnExtremes) {
  // A square wave of 10 periods over 1000 rows into 10 buckets: each bucket keeps a +1 and a -1.
  std::vector<std::int64_t> t(1000);
  std::vector<double> v(1000);
  for (std::size_t i = 0; i < 1000; ++i) {
    t[i] = static_cast<std::int64_t>(i) * 1000;
    v[i] = (i % 100) < 50 ? 1.0 : -1.0;
  }
  const auto keep = minmax_rows(t, {&v}, 10);
  ASSERT_EQ(keep.size(), 20u);
  for (std::size_t k = 0; k < keep.size(); k += 2) EXPECT_NE(v[keep[k]], v[keep[k + 1]]) << k;
}

TEST(Downsample, ZeroBucketsOrShortSeriesKeepEverything) {
  std::vector<std::int64_t> t = {1, 2, 3};
  std::vector<double> v = {3, 1, 2};
  EXPECT_EQ(minmax_rows(t, {&v}, 0).size(), 3u);
  EXPECT_EQ(minmax_rows(t, {&v}, 2).size(), 3u);
}

}  // namespace
}  // namespace g2u::storage
