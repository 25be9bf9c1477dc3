// Min/max bucket downsampling of time series.
#include "storage/downsample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace g2u::storage {

std::vector<std::size_t> minmax_rows(const std::vector<std::int64_t>& t,
                                     const std::vector<const std::vector<double>*>& columns,
                                     std::size_t buckets) {
  std::vector<std::size_t> keep;
  const std::size_t n = t.size();
  if (buckets == 0 || n <= 2 * buckets) {
    keep.resize(n);
    for (std::size_t i = 0; i < n; ++i) keep[i] = i;
    return keep;
  }
  const auto [lo_it, hi_it] = std::minmax_element(t.begin(), t.end());
  const double t0 = static_cast<double>(*lo_it);
  const double span = static_cast<double>(*hi_it) - t0;
  const double width = span > 0 ? span / static_cast<double>(buckets) : 1.0;
  auto bucket_of = [&](std::size_t i) {
    const auto b = static_cast<std::size_t>((static_cast<double>(t[i]) - t0) / width);
    return std::min(b, buckets - 1);
  };
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> lo(buckets), hi(buckets);
  for (const std::vector<double>* col : columns) {
    std::fill(lo.begin(), lo.end(), kNone);
    std::fill(hi.begin(), hi.end(), kNone);
    for (std::size_t i = 0; i < n; ++i) {
      const double v = (*col)[i];
      if (std::isnan(v)) continue;
      const std::size_t b = bucket_of(i);
      if (lo[b] == kNone || v < (*col)[lo[b]]) lo[b] = i;
      if (hi[b] == kNone || v > (*col)[hi[b]]) hi[b] = i;
    }
    for (std::size_t b = 0; b < buckets; ++b) {
      if (lo[b] != kNone) keep.push_back(lo[b]);
      if (hi[b] != kNone && hi[b] != lo[b]) keep.push_back(hi[b]);
    }
  }
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  return keep;
}

}  // namespace g2u::storage
