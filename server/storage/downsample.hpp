// Min/max bucket downsampling of time series (pure): keeps each bucket's extremes in time order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace g2u::storage {

/// Picks the rows to keep from rows sharing the time axis t (sorted or nearly so): the span
/// [t.front(), t.back()] is cut into `buckets` equal time buckets and, for every column, the rows
/// holding each bucket's minimum and maximum (NaN ignored) are kept. Returns row indices in
/// increasing order, at most 2 * buckets * columns.size(). With buckets == 0 returns every row.
std::vector<std::size_t> minmax_rows(const std::vector<std::int64_t>& t,
                                     const std::vector<const std::vector<double>*>& columns,
                                     std::size_t buckets);

}  // namespace g2u::storage
