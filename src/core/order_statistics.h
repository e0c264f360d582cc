// Order statistics of a sample: the values of given ranks, as std::nth_element would leave
// them at those positions. An order statistic is one value whatever the method, so a faster
// selection gives the same bits.
#pragma once

#include <cstddef>
#include <vector>

namespace vigo {

// The values of ranks `lo_rank` <= `hi_rank` (0-based, both < a.size()) of `a`, which is
// reordered. Large samples are first counted into buckets by value (a monotone map, so the
// bucket of each rank is known) and only the two buckets that hold the ranks are selected
// in; small ones, and samples that are not all finite, go to std::nth_element directly.
void twoOrderStatistics(std::vector<double>& a, std::size_t lo_rank, std::size_t hi_rank,
                        double& lo_value, double& hi_value);

}  // namespace vigo
