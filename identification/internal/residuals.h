#ifndef SOFTDOB_IDENTIFICATION_INTERNAL_RESIDUALS_H_
#define SOFTDOB_IDENTIFICATION_INTERNAL_RESIDUALS_H_
// Cost functors of the identification problems (templated, static Create(), measured data
// as double members; the snavely_reprojection_error.h pattern).
#include <ceres/ceres.h>

#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "identification/ident_log.h"
#include "identification/parametrisation.h"
#include "problems/robot_model.h"

namespace softdob {

// Finiteness of a cost function's outputs: the value and, for a ceres::Jet, every
// derivative (ceres::isfinite(Jet) tests the value only). Every cost function here returns
// false when an output is not finite (a diverging simulated transient, an overflowing
// exp): Ceres then rejects the trial step as one of infinite cost (silently with
// logging_type = SILENT), or fails the evaluation at the start point. Returning true with
// a non-finite value instead makes Ceres 2.1 print a table of the whole block per
// evaluation ("Error in evaluating the ResidualBlock", LOG(WARNING) in
// internal/ceres/residual_block.cc) before rejecting it.
inline bool IsFiniteValue(double x) { return std::isfinite(x); }
template <typename T, int N>
bool IsFiniteValue(const ceres::Jet<T, N>& x) {
  return IsFiniteValue(x.a) && x.v.allFinite();
}
template <typename T>
bool AllFinite(const T* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (!IsFiniteValue(x[i])) return false;
  }
  return true;
}
// The residuals r (f.num_residuals()) and every requested Jacobian block (jac as
// CostFunction::Evaluate receives it; may be null) of an evaluation of f.
bool EvaluationIsFinite(const ceres::CostFunction& f, const double* r, double const* const* jac);

// A cost function whose Jacobian costs little more than its residuals (a shooting
// interval: the integration dominates, the forward sensitivities ride along), evaluated
// with every Jacobian block whenever it is evaluated, its last evaluation kept and given
// again for the same parameter values (bit for bit). Ceres' trust-region minimizer
// evaluates every accepted point twice, its cost as a trial step and then its Jacobian, and
// the analysis after a fit evaluates the final point again (the output RMS, the
// information and the sandwich): each of those becomes one integration. The price: a
// rejected trial step pays for its Jacobian too. Measured per sample on the paper's arm
// (docs/identification.md): the full model's SDIRK2 interval 105 us residuals only, 117 us
// with Jacobians; model (2)'s RK4 interval 6.0 and 17.6 us. One object must not be
// evaluated from two threads at once (Ceres evaluates a residual block on one thread, and
// every residual block here has its own cost function).
class CachingCostFunction : public ceres::CostFunction {
 public:
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const final;
  // One evaluation as CostFunction::Evaluate would be without the cache (jacobians, or
  // any of its entries, may be null), leaving the cache as it is: what the benchmarks
  // time.
  bool EvaluateWithoutCache(double const* const* parameters, double* residuals,
                            double** jacobians) const {
    return EvaluateUncached(parameters, residuals, jacobians);
  }

 protected:
  // The evaluation (jacobians, or any of its entries, may be null); the cache asks for
  // every block.
  virtual bool EvaluateUncached(double const* const* parameters, double* residuals,
                                double** jacobians) const = 0;

 private:
  mutable bool valid_ = false, ok_ = false;
  mutable std::vector<double> key_, residuals_;
  mutable std::vector<std::vector<double>> jacobians_;
};

// Statics at one rest phase (eq. (1) with qd = qdd = 0, no contact):
//     f = K(theta_k) q + f_stiff(q; theta_k) + G(q) - A(q; theta_a) u      [N]
// with q the phase's mean posture, K_ii = exp(theta_k[k_index[i]]), the initial model's
// off-diagonal K, the stiffening term of CalcElasticForces, and column j of A scaled by
// exp(theta_a[a_index[j]]). G(q) and A(q) and their q-derivatives at the initial
// parameters are precomputed (they depend on masses and geometry only, which are not
// identified). The residual is
//     r = w f                  (whiten = false)  [N], or
//     r = w J_q(theta)^-1 f    (whiten = true)   [m],
// w = sqrt(samples in the phase) (averaged noise has the same variance in every phase),
// J_q = df/dq at the current parameters. J_q^-1 f is the first-order output error: the
// posture change that would bring q to an equilibrium of the model (f(q + dq) = 0), so
// iid posture noise gives iid residuals whatever theta is (generalised least squares with
// the weight re-evaluated at every theta). A fixed weight (at a guess) would leave the
// errors-in-variables bias of the force residual: with noise, |K q| shrinks with K, so an
// unexcited coordinate's stiffness is pulled to 0. J_q(theta)^-1 f removes that pull on
// the coordinate's own row (noise-free, its Jacobian column vanishes and the rank test
// flags it), but with noise the coupling through J_q^-1 to the excited coordinates can
// still drift it (identification_test Priors.NoisyUnexcitedCoordinatesStayAtTheirPriors:
// 0.015 N/m from 3); a prior decides it (identify.h).
// Parameter blocks: theta_k (num_k), then theta_a (num_a) when num_a > 0. Residuals: nq.
class StaticRestResidual {
 public:
  static constexpr int kStride = 4;
  // q: nq, u: nu. CHECKs sizes.
  StaticRestResidual(const Model& model, const ParameterMap& map, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& u, double weight, bool whiten = false);

  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
    using VecT = Eigen::Matrix<T, Eigen::Dynamic, 1>;
    const int nq = static_cast<int>(q_.size());
    const T* theta_k = p[0];
    const T* theta_a = num_a_ > 0 ? p[1] : nullptr;
    VecT k(nq);
    for (int i = 0; i < nq; ++i) k[i] = exp(theta_k[k_index_[i]]);
    VecT scale(num_a_);
    for (int a = 0; a < num_a_; ++a) scale[a] = exp(theta_a[a]);
    VecT f(nq);
    for (int i = 0; i < nq; ++i) {
      // K q (fixed off-diagonal part, identified diagonal) + G
      f[i] = T(k_offdiag_q_[i] + g_[i]) + k[i] * q_[i];
      // - A u, column j scaled by exp(theta_a)
      for (int j = 0; j < static_cast<int>(a_index_.size()); ++j) {
        if (a_index_[j] < 0) {
          f[i] -= T(au_(i, j));
        } else {
          f[i] -= T(au_(i, j)) * scale[a_index_[j]];
        }
      }
    }
    // Stiffening: K_aa c theta^2 (dx, dy), theta^2 = (dx^2 + dy^2) / d^2
    for (const auto& s : stiffening_) {
      const double theta2 = (q_[s.a] * q_[s.a] + q_[s.a + 1] * q_[s.a + 1]) / (s.d * s.d);
      f[s.a] += k[s.a] * (s.c * theta2 * q_[s.a]);
      f[s.a + 1] += k[s.a] * (s.c * theta2 * q_[s.a + 1]);
    }
    if (whiten_) {
      // J_q = d(K q)/dq + d f_stiff/dq + dG/dq - d(A u)/dq at the current parameters.
      MatT jq = jq_fixed_.cast<T>();
      for (int i = 0; i < nq; ++i) jq(i, i) += k[i];
      for (int a = 0; a < num_a_; ++a) jq -= scale[a] * jq_actuation_[a].cast<T>();
      for (const auto& s : stiffening_) {
        jq.template block<2, 2>(s.a, s.a) += k[s.a] * s.dq.cast<T>();
      }
      f = jq.partialPivLu().solve(f).eval();
    }
    for (int i = 0; i < nq; ++i) r[i] = f[i] * T(weight_);
    return AllFinite(r, nq);  // with Jets: the derivatives too
  }

  static ceres::CostFunction* Create(const Model& model, const ParameterMap& map,
                                     const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                     double weight, bool whiten = false);

 private:
  struct Stiffening {
    int a;
    double c;
    double d;
    Eigen::Matrix2d dq;  // d(c theta^2 (dx, dy))/d(dx, dy) at q
  };
  Eigen::VectorXd q_;
  Eigen::VectorXd g_;            // G(q)
  Eigen::VectorXd k_offdiag_q_;  // (K - diag K) q
  Eigen::MatrixXd au_;           // nq x nu: column j = A(q)[:, j] u_j
  std::vector<int> k_index_;
  std::vector<int> a_index_;
  int num_a_ = 0;
  std::vector<Stiffening> stiffening_;
  double weight_ = 1.0;
  bool whiten_ = false;
  // d(K_offdiag q + G - sum of the fixed columns of A u)/dq at q (nq x nq)
  Eigen::MatrixXd jq_fixed_;
  // per actuation parameter a: d(sum of the columns j with a_index[j] = a of A u)/dq
  std::vector<Eigen::MatrixXd> jq_actuation_;
};

// d(f_elastic(q) + G(q) - A(q) u)/dq of `model` (nq x nq), by one ceres::Jet<double, 1>
// pass per coordinate: minus the state Jacobian of D qd in model (2).
Eigen::MatrixXd CalcStaticForceJacobian(const Model& model, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& u);

// How a shooting interval is integrated: classical RK4 (shooting_rk4.h; explicit, stable
// for h |lambda| <= 2.78) or Alexander's L-stable SDIRK2 (shooting_sdirk.h; implicit, any
// step, order 2). FullShootingResidual takes either; ShootingResidual is RK4 only (model
// (2) on the paper's arm needs one RK4 step per sample).
enum class ShootingIntegrator { kRk4, kSdirk2 };
const char* ShootingIntegratorName(ShootingIntegrator integrator);  // "rk4", "sdirk2"

// The data of one shooting interval, shared by ShootingResidual and FullShootingResidual:
// t: length + 1 sample times, q: length measured postures (rows), u: length inputs (held
// over each interval), RK4 substeps per interval, whether a continuity residual to the
// next node follows, its weight, and the sensitivity refresh (samples; 0: exact).
struct ShootingData {
  ShootingData(const Model& model, const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
               const Eigen::MatrixXd& u, int substeps, bool has_next, double continuity_weight,
               int sensitivity_refresh);  // CHECKs sizes and ranges
  int length() const { return static_cast<int>(q.rows()); }
  Model model;
  Eigen::VectorXd t;
  Eigen::MatrixXd q;
  Eigen::MatrixXd u;
  int substeps;
  bool has_next;
  double continuity_weight;
  int refresh;
  ShootingIntegrator integrator = ShootingIntegrator::kRk4;
};

// Output error by multiple shooting on the quasi-static model (2) without contact:
//     D qd = -K q - f_stiff(q) - G(q) + A(q) u,   D = diag(exp(theta_d)),
// integrated with classical RK4 (`substeps` steps per sample interval, u held over each
// interval: zero-order hold of the logged input) from the node state s_j at sample k0 over
// `length` sample intervals. K, the actuation, masses are the model's (fixed).
// Residuals (nq each):  x(t_{k0+m}) - q_{k0+m}, m = 0..length-1   [m]
//                       and, when there is a next node, continuity
//                       w_c (x(t_{k0+length}) - s_{j+1})          [m]
// Parameter blocks: s_j (nq), theta_d (nq), then s_{j+1} (nq) when has_next.
// Jacobians by forward sensitivities through the RK4 stages: at every stage one Jet pass
// (ceres::Jet, kChunk derivatives per pass) gives the rate F and dF/dx exactly, and
// P = d x / d(s_j, theta_d) (nq x 2 nq) is propagated with the same RK4 weights, which is
// the exact derivative of the discrete integrator (what autodiff of the whole chain would
// give) at one Jet pass per stage instead of one per 8 parameters.
// sensitivity_refresh = N >= 1 (the identification default is 10) evaluates dF/dx once
// every N sample intervals, at the first stage of that interval, and holds it over the
// stages and substeps in between: one Jet pass per N samples instead of 4 per substep
// (0: exact, every stage). The residuals stay exact, so on noise-free data the fit's fixed
// point is unchanged (J^T r = 0 at r = 0), and the Jacobian differs from the exact one by
// O(N h |d(dF/dx)/dt|) (tested), which only changes the Gauss-Newton steps and the
// standard errors by as much. On the paper's arm dF/dx is -D^-1 K plus gravity's slowly
// varying share, so holding it over 0.1 s costs nothing measurable.
class ShootingResidual : public CachingCostFunction {
 public:
  static constexpr int kChunk = 12;  // Jet size of the rate's state Jacobian
  // t: length + 1 sample times, q: length measured postures (rows), u: length inputs.
  ShootingResidual(const Model& model, const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
                   const Eigen::MatrixXd& u, int substeps, bool has_next,
                   double continuity_weight, int sensitivity_refresh = 0);

  static ceres::CostFunction* Create(const Model& model, const Eigen::VectorXd& t,
                                     const Eigen::MatrixXd& q, const Eigen::MatrixXd& u,
                                     int substeps, bool has_next, double continuity_weight,
                                     int sensitivity_refresh = 0);

 protected:
  bool EvaluateUncached(double const* const* parameters, double* residuals,
                        double** jacobians) const override;

 private:
  ShootingData data_;
};

// Output error by shooting on the full model (1) without contact, for arms whose inertia
// matters (damping ratio D / (2 sqrt(K B)) of order 1 or less), state x = (q, qd):
//     qdd = B(q)^-1 (A(q) u - f(q) - G(q) - C(q, qd) qd - D qd),  D = diag(exp(theta_d)),
// integrated with classical RK4 as ShootingResidual, or with the L-stable SDIRK2
// (`integrator`, shooting_sdirk.h: the step set by accuracy, not by the fast inertial
// modes), `substeps` steps per sample interval, u held over each sample interval, from the
// node state s_j = (q, qd) over `length` sample intervals.
// Residuals:  q(t_{k0+m}) - q_{k0+m}, m = 0..length-1 (nq each) [m]   and, with a next
//             node, w_c (x(t_{k0+length}) - s_{j+1}) (2 nq) [m, m/s].
// Parameter blocks: s_j (2 nq), theta_d (nq), then s_{j+1} (2 nq) when has_next.
// Jacobians by forward sensitivities through the stages, P = dx/d(s_j, theta_d)
// (2 nq x 3 nq; for SDIRK2 the derivative of the converged stage equations,
// shooting_sdirk.h). The rate's state Jacobian: with a the stage's acceleration, R(q, qd) =
// B(q) a + C(q, qd) qd + D qd + f(q) + G(q) - A(q) u gives da/dx = -B^-1 dR/dx; dR/dq of
// B a + f + G - A u by one ceres::Jet pass per 12 coordinates, and the Coriolis term
// C(q, qd) qd (problems/ computes it in double only) by central differences: exact to
// round-off along qd, where it is quadratic, and O(h^2) along q (h = 1e-6 of the scale of
// q; ~1e-12 relative, tested). Held over sensitivity_refresh samples as ShootingResidual
// (RK4), or, for SDIRK2, its parts held and re-assembled at every stage (shooting_sdirk.h).
class FullShootingResidual : public CachingCostFunction {
 public:
  FullShootingResidual(const Model& model, const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
                       const Eigen::MatrixXd& u, int substeps, bool has_next,
                       double continuity_weight, int sensitivity_refresh = 0,
                       ShootingIntegrator integrator = ShootingIntegrator::kRk4);

  static ceres::CostFunction* Create(const Model& model, const Eigen::VectorXd& t,
                                     const Eigen::MatrixXd& q, const Eigen::MatrixXd& u,
                                     int substeps, bool has_next, double continuity_weight,
                                     int sensitivity_refresh = 0,
                                     ShootingIntegrator integrator = ShootingIntegrator::kRk4);

 protected:
  bool EvaluateUncached(double const* const* parameters, double* residuals,
                        double** jacobians) const override;

 private:
  ShootingData data_;
};

// The full model's rate xdot = (qd, qdd) at x = (q, qd) with damping diag(d) and input u,
// and, when fx != nullptr, its state Jacobian (2 nq x 2 nq) as FullShootingResidual
// computes it; *b_inverse (may be null) gets B(q)^-1. False when x or the result is not
// finite (a diverging trial step; the functor then returns false and Ceres rejects the
// step).
// *parts (may be null), when fx is computed: the parts it was assembled from
// (RateJacobianParts).
struct RateJacobianParts;
bool CalcFullModelRate(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       const Eigen::VectorXd& d, Eigen::VectorXd* xdot, Eigen::MatrixXd* fx,
                       Eigen::MatrixXd* b_inverse = nullptr, RateJacobianParts* parts = nullptr);

// The costly parts of the full model's state Jacobian at x = (q, qd), for the residual
// R = B(q) a + C(q, qd) qd + D qd + f(q) + G(q) - A(q) u at fixed a (qdd = -B^-1 dR/dx):
// dB/dq_c and dA/dq_c (one ceres::Jet pass per 12 coordinates), d(f + G)/dq and the
// Coriolis term's d(C qd)/dq, d(C qd)/dqd (central differences). What they leave out, the
// acceleration a, the input u, the damping and B^-1, changes fast after an input step (a
// from the step's unbalanced force to the slow decay within a fraction of a sample on a
// stiff arm) and costs nothing to update: AssembleRateJacobian puts them in. The parts
// change with the posture only (and the Coriolis ones with the velocity, which is small
// beside the damping on the arms here), which is what makes them worth holding over
// sensitivity_refresh samples (shooting_sdirk.h).
struct RateJacobianParts {
  std::vector<Eigen::MatrixXd> dB;  // dB/dq_c, nq of nq x nq
  std::vector<Eigen::MatrixXd> dA;  // dA/dq_c, nq of nq x nu
  Eigen::MatrixXd r_fg;             // d(f + G)/dq
  Eigen::MatrixXd r_cq, r_cv;       // d(C qd)/dq, d(C qd)/dqd
};
// False when a part is not finite.
bool CalcRateJacobianParts(const Model& model, const Eigen::VectorXd& x,
                           RateJacobianParts* parts);
// fx (2 nq x 2 nq) from the parts, the acceleration a and B^-1 at the state, the input u
// and the damping d; false when it is not finite.
bool AssembleRateJacobian(const RateJacobianParts& parts, const Eigen::VectorXd& a,
                          const Eigen::VectorXd& u, const Eigen::VectorXd& d,
                          const Eigen::MatrixXd& b_inverse, Eigen::MatrixXd* fx);

// Equation-error estimate of the damping diagonal, the linear problem that starts the
// output-error fit: over each interval [t_a, t_b] of a chain, integrating model (2) gives
//     D_ii (q_i(t_b) - q_i(t_a)) = int_{t_a}^{t_b} g_i(q, u) dt,
// g = A(q) u - f(q) - G(q) at the model's K and actuation, the integral by the trapezoid
// rule on the samples with u held (zero-order hold). Least squares per coordinate over all
// intervals [k0, k0 + length] of the windows (sample index pairs, end exclusive) of each
// log. Returns NaN for a coordinate whose increments are all zero (not excited).
// full_dynamics: the full model (1) instead, D_ii (q_i(t_b) - q_i(t_a)) = int (g - B qdd -
// C qd)_i dt, with central-difference velocities (B qdd by B at each interval's midpoint
// times the velocity change; C qd by the trapezoid rule).
Eigen::VectorXd EquationErrorDamping(const Model& model, const std::vector<const IdentLog*>& logs,
                                     const std::vector<std::vector<std::pair<int, int>>>& windows,
                                     int length, bool full_dynamics = false);

}  // namespace softdob

#endif  // SOFTDOB_IDENTIFICATION_INTERNAL_RESIDUALS_H_
