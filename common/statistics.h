#pragma once
/// @file
/// Small summary statistics over values. Header-only; free functions on values, safe from any
/// thread.

#include <algorithm>
#include <vector>

namespace sagat {

/// The median of `v` (the mean of the two middle values for an even count); 0 for an empty list.
template <typename T>
double Median(std::vector<T> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? static_cast<double>(v[n / 2]) : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace sagat
