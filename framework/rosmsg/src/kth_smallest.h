// Exact selection of the k-th smallest of many values, faster than std::nth_element on all of
// them (a rotating scan's median azimuth advance: one value per return).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace strata::rosmsg {

/// The value std::nth_element puts at `values + k` (the k-th smallest of the `n` values), found
/// exactly but mostly without selecting over every value: the k-th smallest of a sample of every
/// 64th value brackets it with a few percent of them, one pass counts the values below the
/// bracket and keeps those inside, and the selection runs on those. When the bracket misses
/// (values outside the sample's spread) it runs on all of them. The values are reordered;
/// `inside` is scratch (it keeps its size from call to call: no zero-filling).
inline double kthSmallest(double* values, std::size_t n, std::size_t k,
                          std::vector<double>& inside) {
  constexpr std::size_t kEvery = 64;
  const auto select = [](double* v, std::size_t count, std::size_t i) {
    std::nth_element(v, v + i, v + count);
    return v[i];
  };
  if (n < 16 * kEvery) return select(values, n, k);
  if (inside.size() < n) inside.resize(n);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; i += kEvery) inside[m++] = values[i];
  // The sample's k-th at +-5 % of its size (3.5 standard errors of a median of 1,000 samples).
  const std::size_t at = k * m / n, margin = m / 20 + 1;
  const double lo = select(inside.data(), m, at > margin ? at - margin : 0);
  const double hi = select(inside.data(), m, std::min(m - 1, at + margin));
  std::size_t below = 0, kept = 0;
  for (std::size_t i = 0; i < n; ++i) {  // without branches: which values are kept is data
    const double v = values[i];
    below += v < lo;
    inside[kept] = v;
    kept += (v >= lo) & (v <= hi);
  }
  if (k < below || k - below >= kept) return select(values, n, k);
  return select(inside.data(), kept, k - below);
}

}  // namespace strata::rosmsg
