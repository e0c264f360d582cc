#include "core/order_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace vigo {

namespace {

// What the bucketing needs to beat: std::nth_element is fast on small samples.
constexpr std::size_t kMinBucketedSize = 256;

void selectTwo(std::vector<double>::iterator first, std::vector<double>::iterator last,
               std::size_t lo_rank, std::size_t hi_rank, double& lo_value, double& hi_value) {
  const auto lo_it = first + static_cast<std::ptrdiff_t>(lo_rank);
  const auto hi_it = first + static_cast<std::ptrdiff_t>(hi_rank);
  std::nth_element(first, lo_it, last);
  lo_value = *lo_it;
  if (hi_it > lo_it) std::nth_element(lo_it + 1, hi_it, last);
  hi_value = *hi_it;
}

}  // namespace

void twoOrderStatistics(std::vector<double>& a, std::size_t lo_rank, std::size_t hi_rank,
                        double& lo_value, double& hi_value) {
  const std::size_t n = a.size();
  if (n < kMinBucketedSize) {
    selectTwo(a.begin(), a.end(), lo_rank, hi_rank, lo_value, hi_value);
    return;
  }
  double mn = a[0], mx = a[0];
  for (const double x : a) {
    mn = std::min(mn, x);
    mx = std::max(mx, x);
  }
  if (!std::isfinite(mn) || !std::isfinite(mx) || !std::isfinite(mx - mn)) {
    selectTwo(a.begin(), a.end(), lo_rank, hi_rank, lo_value, hi_value);
    return;
  }
  if (mx == mn) {
    lo_value = hi_value = mn;
    return;
  }
  // About 8 values per bucket. The bucket of x, floor((x - mn) * scale) clamped to the last,
  // never decreases as x grows, so every value of a lower bucket is at most every value of a
  // higher one, and the rank r lies in the bucket where the running count first exceeds r.
  const std::size_t buckets = std::min<std::size_t>(4096, n / 8);
  const double scale = static_cast<double>(buckets) / (mx - mn);
  const auto bucketOf = [&](double x) {
    return std::min(buckets - 1, static_cast<std::size_t>((x - mn) * scale));
  };
  thread_local std::vector<std::uint32_t> count;
  count.assign(buckets, 0);
  for (const double x : a) ++count[bucketOf(x)];
  std::size_t lo_bucket = 0, hi_bucket = 0, lo_before = 0, hi_before = 0, seen = 0;
  bool lo_found = false;
  for (std::size_t b = 0; b < buckets; ++b) {
    if (!lo_found && seen + count[b] > lo_rank) {
      lo_bucket = b, lo_before = seen, lo_found = true;
    }
    if (seen + count[b] > hi_rank) {
      hi_bucket = b, hi_before = seen;
      break;
    }
    seen += count[b];
  }
  // The two buckets' values, the lower bucket's first, each selected in on its own.
  thread_local std::vector<double> in_lo, in_hi;
  in_lo.clear();
  in_hi.clear();
  for (const double x : a) {
    const std::size_t b = bucketOf(x);
    if (b == lo_bucket) in_lo.push_back(x);
    if (b == hi_bucket && hi_bucket != lo_bucket) in_hi.push_back(x);
  }
  if (hi_bucket == lo_bucket) {
    selectTwo(in_lo.begin(), in_lo.end(), lo_rank - lo_before, hi_rank - lo_before, lo_value,
              hi_value);
    return;
  }
  double unused = 0.0;
  selectTwo(in_lo.begin(), in_lo.end(), lo_rank - lo_before, lo_rank - lo_before, lo_value, unused);
  selectTwo(in_hi.begin(), in_hi.end(), hi_rank - hi_before, hi_rank - hi_before, hi_value, unused);
}

}  // namespace vigo
