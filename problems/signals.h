#ifndef SOFTDOB_PROBLEMS_SIGNALS_H_
#define SOFTDOB_PROBLEMS_SIGNALS_H_

// Time signals for scenario inputs and loads: steps, ramps and piecewise sequences, each a
// std::function<Eigen::VectorXd(double t)> (the Scenario's input / tau_ext). Each also
// reports its discontinuities, to put into Scenario::breakpoints.

#include <functional>
#include <vector>

#include <Eigen/Core>

namespace softdob {

using Signal = std::function<Eigen::VectorXd(double t)>;

// before for t < t0, after for t >= t0.
Signal StepSignal(double t0, const Eigen::VectorXd& before, const Eigen::VectorXd& after);

// from for t <= t0, to for t >= t1, linear in between (continuous: no breakpoint needed,
// but its kinks at t0 and t1 are worth listing).
Signal RampSignal(double t0, double t1, const Eigen::VectorXd& from, const Eigen::VectorXd& to);

// A sequence of holds: values[k] on [times[k], times[k+1]), values[0] before times[0],
// the last value after the last time. If ramp > 0, each change is a linear ramp of that
// duration starting at times[k] (like a pressure controller's rise time).
// CHECKs: times strictly increasing, sizes equal.
Signal SequenceSignal(const std::vector<double>& times, const std::vector<Eigen::VectorXd>& values,
                      double ramp = 0.0);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_SIGNALS_H_
