#include "estimation/estimate_metrics.h"

#include <glog/logging.h>

#include <cmath>
#include <limits>

namespace softdob {

EstimateErrors CalcEstimateErrors(const Eigen::VectorXd& t, const Eigen::MatrixXd& tau_hat,
                                  const Eigen::MatrixXd& tau_ext, double zero_tol) {
  const int n = static_cast<int>(t.size());
  CHECK_GE(n, 1);
  CHECK(tau_hat.rows() == n && tau_ext.rows() == n && tau_hat.cols() == tau_ext.cols())
      << "expected " << n << " x " << tau_hat.cols() << " tables, got " << tau_hat.rows()
      << " x " << tau_hat.cols() << " and " << tau_ext.rows() << " x " << tau_ext.cols();
  EstimateErrors e;
  e.contact_time = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    if (tau_ext.row(k).cwiseAbs().maxCoeff() > zero_tol) {
      e.contact_time = t[k];
      e.has_contact = true;
      break;
    }
  }
  const Eigen::MatrixXd err = tau_hat - tau_ext;
  e.steady_state_error = err.row(n - 1).cwiseAbs().maxCoeff();
  const double scale = tau_ext.row(n - 1).cwiseAbs().maxCoeff();
  e.steady_state_error_relative = scale > zero_tol ? e.steady_state_error / scale
                                                   : e.steady_state_error;
  for (int k = 0; k < n && t[k] < e.contact_time; ++k) {
    e.peak_error_before_contact =
        std::max(e.peak_error_before_contact, err.row(k).cwiseAbs().maxCoeff());
    e.peak_estimate_before_contact =
        std::max(e.peak_estimate_before_contact, tau_hat.row(k).cwiseAbs().maxCoeff());
  }
  e.rmse_per_component = (err.array().square().colwise().sum() / n).sqrt().transpose();
  e.rmse = std::sqrt(err.array().square().sum() / (static_cast<double>(n) * err.cols()));
  return e;
}

}  // namespace softdob
