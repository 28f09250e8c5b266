#ifndef SOFTDOB_ESTIMATION_FILTER_H_
#define SOFTDOB_ESTIMATION_FILTER_H_

// Internal filters eta' = f(eta, q, u) of the general observer class, the paper's eq. (3).
//
// A filter provides both the continuous right-hand side f (the observer needs eta' for
// the correction gamma' of eq. (3)) and its own discretisation over a sample interval,
// with q and u linear between two consecutive samples (first-order hold), so that each
// filter can use the scheme that suits it (exact for linear filters). Advance must be
// stable for every dt > 0 and allocation-free.

#include <Eigen/Core>

namespace softdob {

class Filter {
 public:
  virtual ~Filter() = default;
  // k, the size of eta (0 for no filter).
  virtual int size() const = 0;
  // The filter state at rest for constant (q, u) (eta' = 0): the state Reset starts from.
  virtual void CalcRestState(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                             Eigen::VectorXd* eta) const = 0;
  // eta' = f(eta, q, u).
  virtual void CalcDerivative(const Eigen::VectorXd& eta, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& u, Eigen::VectorXd* eta_dot) const = 0;
  // eta(t0 + dt) from eta0 = eta(t0), with q, u linear from (q0, u0) to (q1, u1).
  // eta1 must not alias eta0. dt > 0.
  virtual void Advance(double dt, const Eigen::VectorXd& eta0, const Eigen::VectorXd& q0,
                       const Eigen::VectorXd& u0, const Eigen::VectorXd& q1,
                       const Eigen::VectorXd& u1, Eigen::VectorXd* eta1) = 0;
};

// No internal state (eq. (11)).
class NullFilter final : public Filter {
 public:
  int size() const override { return 0; }
  void CalcRestState(const Eigen::VectorXd&, const Eigen::VectorXd&,
                     Eigen::VectorXd* eta) const override {
    eta->resize(0);
  }
  void CalcDerivative(const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
                      Eigen::VectorXd* eta_dot) const override {
    eta_dot->resize(0);
  }
  void Advance(double, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
               const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd* eta1) override {
    eta1->resize(0);
  }
};

// The third-order filter of eq. (12), per coordinate of q (eta = [eta1; eta2; eta3],
// each of size nq, k = 3 nq):
//     eta1' = -p eta1 + p q
//     eta2' = -p^2 eta1 - p eta2 + p^2 q
//     eta3' = -p^3 eta1 - p^2 eta2 - p eta3 + p^3 q
// i.e. eta1 = p/(s+p) q, eta2 = p^2 s/(s+p)^2 q (a filtered q'), eta3 = p^3 s^2/(s+p)^3 q
// (a filtered qdd, unit DC gain), p > 0 [1/s] the pole (the paper: 10).
//
// Discretisation: exact for q linear over the step. With the per-coordinate 3x3 system
// matrix M and input vector b, exp([[M dt, b dt, 0], [0, 0, 1], [0, 0, 0]]) (5x5, Eigen's
// MatrixFunctions) = [[E, Ga, Gb], ...] gives eta(t1) = E eta(t0) + Ga q0 + Gb (q1 - q0).
// The eigenvalues of M are all -p, so |E| -> 0 for large dt: stable for every dt > 0.
// The 5x5 exponential is recomputed only when dt changes.
class ThirdOrderFilter final : public Filter {
 public:
  ThirdOrderFilter(int nq, double p);
  int size() const override { return 3 * nq_; }
  int nq() const { return nq_; }
  double pole() const { return p_; }
  // Offset of eta3 in eta.
  int eta3_offset() const { return 2 * nq_; }
  void CalcRestState(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                     Eigen::VectorXd* eta) const override;
  void CalcDerivative(const Eigen::VectorXd& eta, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& u, Eigen::VectorXd* eta_dot) const override;
  void Advance(double dt, const Eigen::VectorXd& eta0, const Eigen::VectorXd& q0,
               const Eigen::VectorXd& u0, const Eigen::VectorXd& q1, const Eigen::VectorXd& u1,
               Eigen::VectorXd* eta1) override;

 private:
  int nq_;
  double p_;
  double cached_dt_ = -1.0;
  Eigen::Matrix3d E_;
  Eigen::Vector3d ga_, gb_;
};

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_FILTER_H_
