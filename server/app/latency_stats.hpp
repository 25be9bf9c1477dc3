// Rolling latency samples with percentiles, for the health section of /api/state.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "api/snapshot.hpp"

namespace g2u::app {

/// Keeps the last `capacity` samples (microseconds); percentiles over those.
class LatencyStats {
 public:
  explicit LatencyStats(std::size_t capacity = 2048) : ring_(capacity, 0.0) {}
  void add(double us) {
    ring_[next_] = us;
    next_ = (next_ + 1) % ring_.size();
    if (count_ < ring_.size()) ++count_;
    ++total_;
  }
  api::Percentiles percentiles() const {
    api::Percentiles p;
    p.samples = total_;
    if (count_ == 0) return p;
    std::vector<double> v(ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(count_));
    auto at = [&v](double q) {
      const auto k = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
      return v[k];
    };
    p.p50 = at(0.50);
    p.p99 = at(0.99);
    return p;
  }

 private:
  std::vector<double> ring_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace g2u::app
