// Tests of the network model in simulated time: Gilbert-Elliott burst statistics against the
// requested means, the `wifi` jitter profile's spike rate, latency, bunching and order, the
// i.i.d. impairments, determinism and the validation messages.
#include "glove/net_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace g2u::glove {
namespace {

constexpr double kRate = 200.0;
constexpr std::uint64_t kPeriodUs = 5000;
constexpr std::uint64_t kT0 = 1'000'000;

/// Every datagram of `seconds` of frames at 200 Hz (frame k sent at kT0 + 5 ms * k), in sending order.
std::vector<Datagram> simulate(const Impairments& p, double seconds, std::uint64_t seed,
                               NetStats* stats = nullptr) {
  NetworkModel net(p, kRate, seed);
  std::vector<Datagram> out;
  const auto n = static_cast<std::uint64_t>(seconds * kRate);
  for (std::uint64_t k = 0; k < n; ++k) net.send(k, kT0 + k * kPeriodUs, "x", out);
  if (stats != nullptr) *stats = net.stats();
  return out;
}

struct Runs {
  std::size_t count = 0;
  double mean_len_ms = 0.0;   ///< mean run of consecutive lost frames, in frame periods * 5 ms
  double mean_every_s = 0.0;  ///< mean time between the starts of two runs
};

/// Runs of lost frames (sample indices missing from the deliveries).
Runs loss_runs(const std::vector<Datagram>& d, std::uint64_t n) {
  std::vector<bool> got(n, false);
  for (const Datagram& x : d) got[x.k] = true;
  std::vector<std::uint64_t> starts, lengths;
  for (std::uint64_t k = 0; k < n; ++k) {
    if (got[k]) continue;
    if (k == 0 || got[k - 1]) {
      starts.push_back(k);
      lengths.push_back(0);
    }
    ++lengths.back();
  }
  Runs r;
  r.count = starts.size();
  if (r.count < 2) return r;
  double sum = 0;
  for (auto l : lengths) sum += static_cast<double>(l);
  r.mean_len_ms = sum / static_cast<double>(r.count) * 5.0;
  r.mean_every_s =
      static_cast<double>(starts.back() - starts.front()) / static_cast<double>(r.count - 1) * 0.005;
  return r;
}

TEST(NetworkModel, BurstLossMatchesTheRequestedMeans) {
  struct Case {
    double burst_ms, every_s;
  };
  for (const Case c : {Case{40.0, 5.0}, Case{20.0, 2.0}, Case{100.0, 10.0}}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      Impairments p;
      p.burst_ms = c.burst_ms;
      p.burst_every_s = c.every_s;
      NetStats st;
      const double seconds = 3600.0;  // an hour: 360..1800 bursts, sampling error of the means 2.5..6 %
      const auto d = simulate(p, seconds, seed, &st);
      const Runs r = loss_runs(d, static_cast<std::uint64_t>(seconds * kRate));
      EXPECT_EQ(r.count, st.bursts) << c.burst_ms;  // with no i.i.d. loss every run is one burst
      EXPECT_EQ(st.lost, st.burst_lost);
      EXPECT_NEAR(r.mean_len_ms, c.burst_ms, 0.15 * c.burst_ms) << c.burst_ms << " seed " << seed;
      EXPECT_NEAR(r.mean_every_s, c.every_s, 0.15 * c.every_s) << c.burst_ms << " seed " << seed;
      // Delivered frames go out at once (no jitter asked for).
      for (const Datagram& x : d) ASSERT_EQ(x.at_us, kT0 + x.k * kPeriodUs);
    }
  }
}

TEST(NetworkModel, BurstsAddToIidLoss) {
  Impairments p;
  p.loss = 0.01;
  p.burst_ms = 25.0;
  p.burst_every_s = 5.0;
  NetStats st;
  simulate(p, 1800.0, 4, &st);
  const double frames = 1800.0 * kRate;
  // Bad-state share = 25 ms / 5 s = 0.5 %; i.i.d. 1 % of the rest.
  EXPECT_NEAR(static_cast<double>(st.burst_lost) / frames, 0.005, 0.001);
  EXPECT_NEAR(static_cast<double>(st.lost - st.burst_lost) / frames, 0.01 * 0.995, 0.001);
}

std::vector<double> arrival_gaps_ms(const std::vector<Datagram>& d) {
  std::vector<double> g;
  for (std::size_t i = 1; i < d.size(); ++i)
    g.push_back(static_cast<double>(d[i].at_us - d[i - 1].at_us) * 1e-3);
  return g;
}

TEST(NetworkModel, WifiSpikesHaveTheDocumentedRateLengthAndBunching) {
  Impairments p;
  p.jitter_profile = JitterProfile::wifi;
  p.wifi.short_hold_rate_hz = 0.0;  // spikes alone, so every long gap is one
  const double seconds = 3600.0;
  NetStats st;
  const auto d = simulate(p, seconds, 5, &st);
  ASSERT_EQ(d.size(), static_cast<std::size_t>(seconds * kRate));    // nothing lost
  EXPECT_NEAR(static_cast<double>(st.spikes) / seconds, 0.2, 0.02);  // 720 expected, sd 27
  // Order is kept (one radio queue) and latency is 1..4 ms outside holds.
  std::size_t bunches = 0, bunched = 0, long_gaps = 0;
  double sum_gap = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::uint64_t sent = kT0 + d[i].k * kPeriodUs;
    ASSERT_GE(d[i].at_us, sent + 1000);
    if (i > 0) ASSERT_GT(d[i].k, d[i - 1].k);
    if (i == 0) continue;
    const double gap_ms = static_cast<double>(d[i].at_us - d[i - 1].at_us) * 1e-3;
    ASSERT_LE(gap_ms, 150.0 + 5.0 + 3.0 + 0.1);  // the longest spike plus a frame and the latency spread
    if (gap_ms < 45.0) continue;
    ++long_gaps;
    sum_gap += gap_ms;
    // The frames sent during the hold arrive together, 0.1 ms apart (release_gap_ms).
    std::size_t j = i + 1;
    while (j < d.size() && d[j].at_us - d[j - 1].at_us <= 1000) ++j;
    ++bunches;
    bunched += j - i;
  }
  // Every spike makes one long gap, except the ~2 % that start inside the previous one.
  EXPECT_NEAR(static_cast<double>(long_gaps), static_cast<double>(st.spikes),
              0.05 * static_cast<double>(st.spikes));
  EXPECT_NEAR(sum_gap / static_cast<double>(long_gaps), 100.0 + 2.5,
              5.0);  // uniform 50..150 plus half a frame
  // A 100 ms hold queues 20 frames on average; all but the last few leave back to back.
  EXPECT_NEAR(static_cast<double>(bunched) / static_cast<double>(bunches), 20.0, 3.0);
  EXPECT_NEAR(static_cast<double>(st.held) / static_cast<double>(d.size()), 0.2 * 0.100, 0.003);
}

TEST(NetworkModel, WifiProfileDefaultsGiveShortHoldsAndSpikes) {
  Impairments p;
  p.jitter_profile = JitterProfile::wifi;
  const double seconds = 3600.0;
  NetStats st;
  const auto d = simulate(p, seconds, 6, &st);
  EXPECT_NEAR(static_cast<double>(st.short_holds) / seconds, 1.0, 0.06);
  EXPECT_NEAR(static_cast<double>(st.spikes) / seconds, 0.2, 0.02);
  // Held share of the time: 1/s * 27.5 ms + 0.2/s * 100 ms = 4.75 % (less the overlaps).
  EXPECT_NEAR(static_cast<double>(st.held) / static_cast<double>(d.size()), 0.0475, 0.006);
  const auto gaps = arrival_gaps_ms(d);
  const auto over = [&](double ms) {
    return std::count_if(gaps.begin(), gaps.end(), [ms](double g) { return g > ms; });
  };
  EXPECT_GT(over(60.0), 0.2 * seconds * 0.8);  // most spikes make a gap over 60 ms
  EXPECT_LT(over(60.0), 0.2 * seconds * 1.05);
  EXPECT_EQ(over(210.0), 0);
}

TEST(NetworkModel, IidImpairmentsAndUniformJitterAsBefore) {
  Impairments p;
  p.loss = 0.05;
  p.duplicate = 0.04;
  p.reorder = 0.02;
  p.jitter_ms = 3.0;
  NetStats st;
  const double seconds = 600.0;
  const auto d = simulate(p, seconds, 7, &st);
  const double frames = seconds * kRate;
  EXPECT_NEAR(static_cast<double>(st.lost) / frames, 0.05, 0.003);
  EXPECT_NEAR(static_cast<double>(st.duplicated) / (frames - static_cast<double>(st.lost)), 0.04, 0.003);
  EXPECT_NEAR(static_cast<double>(st.reordered) / frames, 0.02 * 0.95, 0.003);
  // Every frame not lost goes out (the last one may still be held back when the run ends).
  EXPECT_NEAR(static_cast<double>(d.size()),
              frames - static_cast<double>(st.lost) + static_cast<double>(st.duplicated), 1.0);
  std::size_t late = 0;
  for (const Datagram& x : d) {
    const std::uint64_t sent = kT0 + x.k * kPeriodUs;
    ASSERT_GE(x.at_us, sent);
    ASSERT_LE(x.at_us, sent + 10 * kPeriodUs);  // a reordered frame leaves with the next one sent
    late += x.at_us > sent + 3000 ? 1 : 0;
  }
  EXPECT_LE(static_cast<double>(late),
            1.1 * static_cast<double>(st.reordered));  // only those exceed the jitter
}

TEST(NetworkModel, SameSeedSameDeliveries) {
  Impairments p;
  p.jitter_profile = JitterProfile::wifi;
  p.burst_ms = 30.0;
  p.burst_every_s = 3.0;
  p.duplicate = 0.01;
  const auto a = simulate(p, 120.0, 11), b = simulate(p, 120.0, 11), c = simulate(p, 120.0, 12);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].k, b[i].k);
    ASSERT_EQ(a[i].at_us, b[i].at_us);
  }
  EXPECT_TRUE(a.size() != c.size() ||
              !std::equal(a.begin(), a.end(), c.begin(),
                          [](const Datagram& x, const Datagram& y) { return x.at_us == y.at_us; }));
}

TEST(NetworkModel, BadValuesAreRefusedWithTheOptionNamed) {
  struct Case {
    Impairments p;
    const char* message;
  };
  std::vector<Case> cases;
  Impairments p;
  p.burst_ms = 40.0;
  cases.push_back({p, "--burst-ms and --burst-every go together"});
  p.burst_ms = 2.0;
  p.burst_every_s = 1.0;
  cases.push_back({p, "--burst-ms: a burst lasts at least one frame period (5 ms at 200 Hz)"});
  p.burst_ms = 40.0;
  p.burst_every_s = 0.04;
  cases.push_back({p, "--burst-every: the mean time between burst starts must be at least"});
  p = {};
  p.jitter_profile = JitterProfile::wifi;
  p.jitter_ms = 5.0;
  cases.push_back({p, "--jitter-ms and --jitter-profile wifi exclude each other"});
  p.jitter_ms = 0.0;
  p.wifi.spike_min_ms = 200.0;
  cases.push_back({p, "jitter profile wifi: every [min, max]"});
  p = {};
  p.loss = 1.0;
  cases.push_back({p, "--loss"});
  for (const Case& c : cases) {
    const std::string why = validate(c.p, kRate);
    EXPECT_NE(why.find(c.message), std::string::npos) << why;
    EXPECT_THROW(NetworkModel(c.p, kRate, 1), std::invalid_argument) << c.message;
  }
  EXPECT_EQ(validate(Impairments{}, kRate), "");
}

}  // namespace
}  // namespace g2u::glove
