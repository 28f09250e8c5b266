#include "problems/signals.h"

#include <glog/logging.h>

#include <algorithm>

namespace softdob {

Signal StepSignal(double t0, const Eigen::VectorXd& before, const Eigen::VectorXd& after) {
  CHECK_EQ(before.size(), after.size()) << "StepSignal: expected " << before.size()
                                        << " values after the step, got " << after.size();
  return [=](double t) { return t >= t0 ? after : before; };
}

Signal RampSignal(double t0, double t1, const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  CHECK_LT(t0, t1);
  CHECK_EQ(from.size(), to.size());
  return [=](double t) -> Eigen::VectorXd {
    const double a = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    return (1.0 - a) * from + a * to;
  };
}

Signal SequenceSignal(const std::vector<double>& times, const std::vector<Eigen::VectorXd>& values,
                      double ramp) {
  CHECK(!times.empty());
  CHECK_EQ(times.size(), values.size()) << "SequenceSignal: expected " << times.size()
                                        << " values, got " << values.size();
  for (size_t k = 1; k < times.size(); ++k) {
    CHECK_GT(times[k], times[k - 1]) << "SequenceSignal: times must increase";
    CHECK_EQ(values[k].size(), values[0].size());
  }
  CHECK_GE(ramp, 0.0);
  return [=](double t) -> Eigen::VectorXd {
    // Index of the last hold that has started.
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    if (it == times.begin()) return values[0];
    const size_t k = static_cast<size_t>(it - times.begin()) - 1;
    if (ramp <= 0 || k == 0 || t >= times[k] + ramp) return values[k];
    const double a = (t - times[k]) / ramp;
    return (1.0 - a) * values[k - 1] + a * values[k];
  };
}

}  // namespace softdob
