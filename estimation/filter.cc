#include "estimation/filter.h"

#include <glog/logging.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace softdob {

ThirdOrderFilter::ThirdOrderFilter(int nq, double p) : nq_(nq), p_(p) {
  CHECK_GT(nq, 0);
  CHECK(p > 0 && std::isfinite(p)) << "ThirdOrderFilter: pole must be positive, got " << p;
}

void ThirdOrderFilter::CalcRestState(const Eigen::VectorXd& q, const Eigen::VectorXd&,
                                     Eigen::VectorXd* eta) const {
  CHECK_EQ(q.size(), nq_) << "q: expected " << nq_ << ", got " << q.size();
  eta->setZero(3 * nq_);
  // At rest eta1 = q (unit DC gain), eta2 = eta3 = 0.
  eta->head(nq_) = q;
}

void ThirdOrderFilter::CalcDerivative(const Eigen::VectorXd& eta, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd&, Eigen::VectorXd* eta_dot) const {
  DCHECK_EQ(eta.size(), 3 * nq_);
  DCHECK_EQ(q.size(), nq_);
  eta_dot->resize(3 * nq_);
  const double p = p_, p2 = p * p, p3 = p2 * p;
  const auto e1 = eta.segment(0, nq_);
  const auto e2 = eta.segment(nq_, nq_);
  const auto e3 = eta.segment(2 * nq_, nq_);
  // Eq. (12): eta' = [[-p, 0, 0], [-p^2, -p, 0], [-p^3, -p^2, -p]] eta + [p, p^2, p^3] q
  eta_dot->segment(0, nq_) = p * (q - e1);
  eta_dot->segment(nq_, nq_) = p2 * (q - e1) - p * e2;
  eta_dot->segment(2 * nq_, nq_) = p3 * (q - e1) - p2 * e2 - p * e3;
}

void ThirdOrderFilter::Advance(double dt, const Eigen::VectorXd& eta0, const Eigen::VectorXd& q0,
                               const Eigen::VectorXd&, const Eigen::VectorXd& q1,
                               const Eigen::VectorXd&, Eigen::VectorXd* eta1) {
  DCHECK_GT(dt, 0.0);
  DCHECK_EQ(eta0.size(), 3 * nq_);
  if (dt != cached_dt_) {
    const double p = p_, p2 = p * p, p3 = p2 * p;
    Eigen::Matrix<double, 5, 5> z = Eigen::Matrix<double, 5, 5>::Zero();
    z.topLeftCorner<3, 3>() << -p, 0, 0, -p2, -p, 0, -p3, -p2, -p;
    z.topLeftCorner<3, 3>() *= dt;
    z.block<3, 1>(0, 3) << p * dt, p2 * dt, p3 * dt;
    z(3, 4) = 1.0;
    const Eigen::Matrix<double, 5, 5> ez = z.exp();
    E_ = ez.topLeftCorner<3, 3>();
    ga_ = ez.block<3, 1>(0, 3);
    gb_ = ez.block<3, 1>(0, 4);
    cached_dt_ = dt;
  }
  eta1->resize(3 * nq_);
  for (int j = 0; j < nq_; ++j) {
    const Eigen::Vector3d x(eta0[j], eta0[nq_ + j], eta0[2 * nq_ + j]);
    // eta(t1) = E eta(t0) + Ga q0 + Gb (q1 - q0), exact for q linear over the step
    const Eigen::Vector3d y = E_ * x + ga_ * q0[j] + gb_ * (q1[j] - q0[j]);
    (*eta1)[j] = y[0];
    (*eta1)[nq_ + j] = y[1];
    (*eta1)[2 * nq_ + j] = y[2];
  }
}

}  // namespace softdob
