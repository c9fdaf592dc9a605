// Sample statistics of a list of values, summed in order (so a result is the same bits
// wherever it is computed): every mean and standard deviation the project reports comes from
// here.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace crawler::core {

// Arithmetic mean; NaN for no values.
inline double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// Sample standard deviation (n - 1) about `mean_value`; 0 for fewer than two values.
inline double sampleStddev(const std::vector<double>& v, double mean_value) {
  if (v.size() < 2) return 0.0;
  double ss = 0.0;
  for (double x : v) ss += (x - mean_value) * (x - mean_value);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

struct Summary {
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;  // all 0 for no values
};
inline Summary summarize(const std::vector<double>& v) {
  Summary s;
  if (v.empty()) return s;
  s.mean = mean(v);
  s.std = sampleStddev(v, s.mean);
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

}  // namespace crawler::core
