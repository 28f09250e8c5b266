#ifndef SOFTDOB_BENCHMARKS_REPRODUCE_CLAIM_UTIL_H_
#define SOFTDOB_BENCHMARKS_REPRODUCE_CLAIM_UTIL_H_

// The small statistics and formatting helpers the claim groups share (one copy for
// benchmarks/reproduce/). The median is the library's (estimation/evaluation.h: the mean of
// the two middle values for an even count, NaN for an empty list).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimation/evaluation.h"

namespace softdob::reproduce {

using ::softdob::Median;

// A number in a claim's note: %.3g.
inline std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

// "[x, y, z]", each as Fmt.
inline std::string FmtVec(const Eigen::Vector3d& v) {
  return "[" + Fmt(v.x()) + ", " + Fmt(v.y()) + ", " + Fmt(v.z()) + "]";
}

// The arithmetic mean (summed in order); NaN for an empty list.
inline double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0.0;
  for (double x : v) s += x;
  return s / v.size();
}

// The sample standard deviation (n - 1); NaN for fewer than 2 values.
inline double Std(const std::vector<double>& v) {
  if (v.size() < 2) return std::nan("");
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

// The first row of the sorted times t at or after `time` (1e-9 s tolerance), clamped to the
// last row.
inline Eigen::Index RowAt(const Eigen::VectorXd& t, double time) {
  const auto it = std::lower_bound(t.data(), t.data() + t.size(), time - 1e-9);
  return std::min<Eigen::Index>(it - t.data(), t.size() - 1);
}

}  // namespace softdob::reproduce

#endif  // SOFTDOB_BENCHMARKS_REPRODUCE_CLAIM_UTIL_H_
