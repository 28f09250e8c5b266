#ifndef SOFTDOB_ESTIMATION_ESTIMATE_METRICS_H_
#define SOFTDOB_ESTIMATION_ESTIMATE_METRICS_H_

// Error figures of an estimate against ground truth (softdob_estimate's summary.json and
// softdob_reproduce's claims).

#include <Eigen/Core>

namespace softdob {

struct EstimateErrors {
  double contact_time = 0.0;  // first t with tau_ext != 0 [s]; +inf when never
  bool has_contact = false;
  // max_i |tau_hat_i - tau_ext_i| at the last sample [N], and that divided by
  // max_i |tau_ext_i| at the last sample (0 / 0 -> the absolute value).
  double steady_state_error = 0.0;
  double steady_state_error_relative = 0.0;
  // max over t < contact_time of ||tau_hat - tau_ext||_inf [N] (the whole log without
  // contact): the cross-talk from dynamic forces before the contact.
  double peak_error_before_contact = 0.0;
  // max over t < contact_time of ||tau_hat||_inf [N].
  double peak_estimate_before_contact = 0.0;
  double rmse = 0.0;  // over all samples and components [N]
  Eigen::VectorXd rmse_per_component;
};

// t (N), tau_hat and tau_ext (N x nq). `zero_tol` [N]: |tau_ext| at or below it counts as
// no contact.
EstimateErrors CalcEstimateErrors(const Eigen::VectorXd& t, const Eigen::MatrixXd& tau_hat,
                                  const Eigen::MatrixXd& tau_ext, double zero_tol = 1e-12);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_ESTIMATE_METRICS_H_
