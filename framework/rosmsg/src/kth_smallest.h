// Exact selection of the k-th smallest of many values, faster than std::nth_element on all of
// them (a rotating scan's median azimuth advance: one value per return).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace strata::rosmsg {

/// The value std::nth_element puts at `values.begin() + k` (the k-th smallest), found exactly but
/// mostly without selecting over every value: the k-th smallest of a sample of every 64th value
/// brackets it with a few percent of them, one pass counts the values below the bracket and
/// keeps those inside, and the selection runs on those. When the bracket misses (values outside
/// the sample's spread) it runs on all of them. `values` is reordered; `inside` is scratch.
inline double kthSmallest(std::vector<double>& values, std::size_t k, std::vector<double>& inside) {
  constexpr std::size_t kEvery = 64;
  const std::size_t n = values.size();
  const auto select = [](std::vector<double>& v, std::size_t i) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
    return v[i];
  };
  if (n < 16 * kEvery) return select(values, k);
  inside.clear();
  for (std::size_t i = 0; i < n; i += kEvery) inside.push_back(values[i]);
  // The sample's k-th at +-5 % of its size (3.5 standard errors of a median of 1,000 samples).
  const std::size_t m = inside.size(), at = k * m / n, margin = m / 20 + 1;
  const double lo = select(inside, at > margin ? at - margin : 0);
  const double hi = select(inside, std::min(m - 1, at + margin));
  std::size_t below = 0, kept = 0;
  inside.resize(n);
  for (const double v : values) {  // without branches: which values are kept is data
    below += v < lo;
    inside[kept] = v;
    kept += (v >= lo) & (v <= hi);
  }
  inside.resize(kept);
  if (k < below || k - below >= kept) return select(values, k);
  return select(inside, k - below);
}

}  // namespace strata::rosmsg
