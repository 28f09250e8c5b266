#ifndef SOFTDOB_ESTIMATION_GAIN_SCHEDULE_H_
#define SOFTDOB_ESTIMATION_GAIN_SCHEDULE_H_

// A parametrised family of gain schedules for the general observer of eq. (3)
// (disturbance_observer.h), covering eq. (11), eq. (12) and the two schedules the paper
// names but never tries (Sec. III-B): lower gamma while an estimate of the dynamic forces
// ||B qdd + C qd|| is large, and raise gamma once u has been constant for a while.
//
//     gamma(eta, u) = gamma0 * g_des * g_dyn * g_quiet * g_move                   [1/s]
//     g_des   = 1 / (2 (1 + ||w eta3||^2))            (eq. (12); 1 when off)
//     g_dyn   = 1 / (1 + ||B(eta1) eta3||^2 / f_ref^2) (1 when off)
//     g_quiet = 1 + r / (1 + ||u - v||^2 / u_ref^2)    (1 when off)
//     g_move  = 1 + b m / (1 + ||u - v||^2 / u_ref^2),  m = s / (1 + s),
//               s = ||eta2||^2 / v_ref^2              (1 when off)
//
// g_move is softdob's own contact-onset schedule (not in the paper): it raises gamma while
// q moves (eta2 ~ q') although u has been quiet, which on the quasi-static model (2) means
// a fresh external force (D q' = r(q, u) + tau_ext), and falls back to 1 at rest, so the
// steady-state gain and hence the steady-state noise (Theorem 3) are unchanged. It shares
// v and u_ref with g_quiet (used even when g_quiet is off).
//
// Filter state (ScheduleFilter), k = 3 nq + nu:
//     eta = [eta1; eta2; eta3; v], eta1..3 the third-order filter of eq. (12) with pole p
//     (eta2 ~ q', eta3 ~ qdd, filter.h), and v' = a (u - v) a first-order low-pass of u
//     with pole a: ||u - v|| jumps with a step in u and decays as e^{-a t} while u is
//     constant, so g_quiet rises from ~1 to 1 + r about 1/a (times log(||du|| / u_ref)) after u
//     stops changing: "time since u changed", filtered.
//
// The dynamic-force estimate uses only B qdd ~ B(eta1) eta3 (the model's mass matrix at
// the filtered configuration): the C qd term is left out, because C(eta1, eta2) eta2 would
// need a second-order Jet pass inside the autodiff gain; on the paper's robot it is
// quadratic in the (small, filtered) velocity and much smaller than B qdd during the
// transients that matter. gamma depends on eta and u only (q' is not measured, docs/paper.md,
// departure 2), and gamma' (the correction of eq. (3)) is computed by AutoDiffGain.
//
// Eq. (11): all three off (gamma = gamma0). Eq. (12) with the paper's values:
// PaperGains() (gamma0 = 10, p = 10, w = 10, desensitize on).

#include <memory>
#include <string>

#include "estimation/disturbance_observer.h"
#include "estimation/filter.h"
#include "estimation/gain.h"
#include "problems/robot_model.h"

namespace softdob {

struct GainScheduleParams {
  double gamma0 = 10.0;  // [1/s], > 0
  double pole = 10.0;    // p of the third-order filter of q [1/s], > 0
  // Eq. (12) desensitisation.
  bool desensitize = true;
  double weight = 10.0;  // w [s^2/m], >= 0
  // Lower gamma while ||B(eta1) eta3|| is large.
  bool dynamic_force = false;
  double force_scale = 0.1;  // f_ref [N], > 0
  // Raise gamma once u has been constant for a while.
  bool quiet_input = false;
  double input_pole = 1.0;    // a [1/s], > 0
  double input_scale = 0.01;  // u_ref [units of u: N m or Pa], > 0
  double raise = 1.0;         // r (dimensionless), >= 0
  // Raise gamma while q moves with u quiet (contact onset), g_move above.
  bool motion_boost = false;
  double velocity_scale = 0.01;  // v_ref [m/s], > 0
  double boost = 1.0;            // b (dimensionless), >= 0
  // Returns true when valid (all values finite and in range), else writes what is wrong.
  bool IsValid(std::string* error) const;
  std::string Describe() const;
};

// The paper's eq. (12) gains: gamma0 = 10, p = 10, w = 10.
GainScheduleParams PaperGains();
// Eq. (11): gamma = gamma0, everything else off.
GainScheduleParams ConstantGains(double gamma0);

// eta = [eta1; eta2; eta3] (ThirdOrderFilter, pole p, size 3 nq) followed by v (nu), the
// low-pass of u with pole a. Both parts are exact for q and u linear over a step and
// stable for every dt > 0. CHECKs nq > 0, nu >= 0, p > 0, a > 0.
class ScheduleFilter final : public Filter {
 public:
  ScheduleFilter(int nq, int nu, double pole, double input_pole);
  int size() const override { return 3 * nq_ + nu_; }
  int eta3_offset() const { return 2 * nq_; }
  int v_offset() const { return 3 * nq_; }
  // eta1 = q, eta2 = eta3 = 0, v = u.
  void CalcRestState(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                     Eigen::VectorXd* eta) const override;
  void CalcDerivative(const Eigen::VectorXd& eta, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& u, Eigen::VectorXd* eta_dot) const override;
  // v(t0 + dt) = e^{-x} v0 + (1 - e^{-x}) u0 + (1 - (1 - e^{-x}) / x) (u1 - u0), x = a dt.
  void Advance(double dt, const Eigen::VectorXd& eta0, const Eigen::VectorXd& q0,
               const Eigen::VectorXd& u0, const Eigen::VectorXd& q1, const Eigen::VectorXd& u1,
               Eigen::VectorXd* eta1) override;

 private:
  int nq_, nu_;
  double a_;
  ThirdOrderFilter third_;
  Eigen::VectorXd e0_, e1_;  // scratch for the third-order part
};

// The gamma of the header comment as a Jet-safe functor (no sqrt, no division at zero).
// The model is used for B(eta1) when dynamic_force is on.
struct ScheduleGain {
  GainScheduleParams params;
  Model model;
  int nq = 0;
  int nu = 0;
  template <typename T>
  T operator()(const T* eta, const T* u) const;
};

// The observer of eq. (3) with ScheduleFilter and AutoDiffGain<ScheduleGain>. The model
// must pass ValidateModel (CHECKed). Throws InputError when !params.IsValid.
std::unique_ptr<DisturbanceObserver> MakeScheduleObserver(const Model& model,
                                                          const GainScheduleParams& params,
                                                          const ObserverOptions& options = {});

extern template class AutoDiffGain<ScheduleGain>;

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_GAIN_SCHEDULE_H_
