#ifndef SOFTDOB_ESTIMATION_MOMENTUM_OBSERVER_H_
#define SOFTDOB_ESTIMATION_MOMENTUM_OBSERVER_H_

// The generalised-momentum disturbance observer (De Luca's residual, the standard
// full-dynamics observer of rigid robots) carried to the PCC model (1):
//     B(q) qdd + C(q, qd) qd + G(q) + K q + D qd = A(q) u + tau_ext.
// With p = B(q) qd and Bdot = C + C^T (dynamics.h's factorisation: Bdot - 2C skew),
//     p' = A u + tau_ext - K q - D qd - G + C^T qd =: beta(q, qd, u) + tau_ext,
// where "K q" is the model's full elastic force (CalcElasticForces: K q plus stiffening).
// The residual
//     r(t) = K_O [ p(t) - p(t0) - int_{t0}^t (beta + r) ds ],   K_O = gamma I,
// satisfies r' = gamma (tau_ext - r) EXACTLY on (1) (no quasi-static assumption), so for a
// piecewise-constant tau_ext stepping at ts:
//     tau_hat(t) = tau_ext + (tau_hat(ts) - tau_ext) exp(-gamma (t - ts)).
// C^T qd = Bdot qd - C qd, with Bdot the derivative of B along qd from one
// ceres::Jet<double, 1> pass of the mass matrix (q + eps qd); C^T qd equals the
// kinetic-energy gradient dT/dq, T = 1/2 qd^T B qd (tested by finite differences).
//
// Which arms it is for: the quasi-static observers of eqs. (11)/(12)
// (disturbance_observer.h) model (2), i.e. they neglect B qdd + C qd; their estimate is
// off by these dynamic forces whenever the arm accelerates (Theorem 2: exact only at
// rest). This observer needs qd (or the filtered derivative below) and the inertia
// (segment masses), and is exact during motion: use it for arms whose inertial forces
// matter (fast motion, heavy segments, light damping). For slow, heavily damped arms the
// quasi-static ones need no velocity and no mass model.
//
// Discretisation (samples at any, possibly irregular, dt > 0): the integral by the
// trapezoid rule over each step, with r at the new sample taken implicitly (Tustin):
//     S_k = S_{k-1} + dt/2 (beta_{k-1} + r_{k-1} + beta_k + r_k),
//     r_k = gamma (p_k - p_0 - S_k)
//  => r_k = [gamma (p_k - p_0 - S_{k-1} - dt/2 (beta_{k-1} + r_{k-1} + beta_k))] / (1 + gamma dt/2).
// Order of accuracy: the trapezoid rule is second order, local error
// -dt^3/12 beta''(xi) per step. On (1) with tau_ext constant over the step this gives
//     r_k - r_{k-1} = gamma [dt (tau_ext - (r_{k-1} + r_k)/2) + e_k],  |e_k| <= dt^3/12 max|beta''|,
// i.e. the Tustin (A-stable, |rho| < 1 for every dt) discretisation of r' = gamma (tau - r),
// rho = (1 - gamma dt/2)/(1 + gamma dt/2) = exp(-gamma dt + (gamma dt)^3/12 + ...), plus
// the forcing e_k. Steady error from e_k: dt^2/12 max|beta''| (second order in dt). The
// sample-to-sample values of q, qd are used as given; fast dynamics unresolved by the
// sample interval (the paper robot's stiff mode, ~4e3 1/s) make beta'' large in the step
// right after a jump of u or tau_ext, where the error is then up to gamma dt/2 |jump of
// beta| (first order in dt), decaying as exp(-gamma (t - ts)).
//
// Velocity from q only (no velocity sensor): FilteredDerivative, the second-order
// low-pass differentiator
//     qd_f = s w^2 / (s^2 + 2 zeta w s + w^2) q     (per coordinate),
// realised as y'' + 2 zeta w y' + w^2 y = w^2 q, qd_f = y', discretised EXACTLY for q
// linear between samples (first-order hold; matrix exponential of the 4x4 augmented
// system), so stable for every dt (eigenvalues of the step map: e^{-zeta w dt ...}, |.| < 1).
// Low-frequency group delay: qd_f(t) ~ qd(t - 2 zeta / w) (phase of the low-pass factor
// -2 zeta omega / w for omega << w); a ramp's slope is reproduced exactly in steady state.
// Default w = 50 rad/s (delay 40 ms at zeta = 1; with 100 Hz samples w must stay well
// below the Nyquist 314 rad/s). White noise on q of std sigma per sample gives qd_f noise of
// std sigma (w^3 dt / (4 zeta))^{1/2} (1.8e-3 m/s for 1e-4 m, w = 50, dt = 0.01, zeta = 1).
// Update(t, q, u) feeds qd_f to the observer. Note: the filter delays the velocity terms
// (B qd, D qd, C^T qd) but not the position terms (K q, G, A u); linearised about rest,
// the mean delay (area between step and response over the step) of tau_hat after a step
// of tau_ext stays 1/gamma (the delayed velocity terms integrate to the same Delta q),
// while the 63 % rise is delayed by only part of 2 zeta / w: measured on the hanging paper
// robot (gamma = 10, 100 Hz) 1/gamma + 0.63..0.67 (2 zeta / w) for w = 25, 50, 100 rad/s
// (tests/estimation/momentum_observer_test.cc).
//
// Online use: construct, Reset, then Update per sample. Update is allocation-free after
// the first call (all scratch is sized at construction / first use). Samples with
// NaN/inf, a non-increasing t, or producing a non-finite state are rejected with the
// UpdateStatus of disturbance_observer.h and change nothing (the estimate is held);
// Update before Reset returns kNotReset.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "estimation/disturbance_observer.h"
#include "problems/dynamics.h"
#include "problems/kinematics.h"
#include "problems/robot_model.h"

namespace softdob {

struct FilteredDerivativeOptions {
  double bandwidth = 50.0;  // w [rad/s]
  double zeta = 1.0;        // damping ratio (1: critically damped, no overshoot)
  bool IsValid(std::string* error) const;
  // Low-frequency group delay 2 zeta / w [s].
  double GroupDelay() const { return 2.0 * zeta / bandwidth; }
};

// qd_f = s w^2 / (s^2 + 2 zeta w s + w^2) q for a vector q (n coordinates).
class FilteredDerivative {
 public:
  // Throws InputError on invalid options.
  FilteredDerivative(int n, const FilteredDerivativeOptions& options = {});
  // At rest on q0: y = q0, qd_f = 0.
  void Reset(double t0, const Eigen::VectorXd& q0);
  // Advances to (t, q), t > last t (CHECKed), q linear in between. Allocation-free.
  void Update(double t, const Eigen::VectorXd& q);
  // Computes the state the step to (t, q) would give, without committing it.
  void Peek(double t, const Eigen::VectorXd& q, Eigen::VectorXd* y, Eigen::VectorXd* qd) const;
  // Commits a state from Peek.
  void Set(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& y, const Eigen::VectorXd& qd);
  const Eigen::VectorXd& qd() const { return v_; }  // the derivative estimate [m/s]
  const Eigen::VectorXd& y() const { return y_; }   // the low-passed q [m]
  bool is_reset() const { return is_reset_; }
  const FilteredDerivativeOptions& options() const { return options_; }

 private:
  // Step matrices for dt (cached for the last dt).
  void StepMatrices(double dt) const;
  FilteredDerivativeOptions options_;
  int n_;
  bool is_reset_ = false;
  double t_ = 0.0;
  Eigen::VectorXd q_, y_, v_;
  mutable double cached_dt_ = -1.0;
  // x1 = Phi x0 + g0 q0 + g1 q1, x = (y, v).
  mutable Eigen::Matrix2d phi_;
  mutable Eigen::Vector2d g0_, g1_;
};

struct MomentumObserverOptions {
  // Used only by Update(t, q, u) / Reset(t, q, u) (velocity not measured).
  FilteredDerivativeOptions velocity_filter;
  bool IsValid(std::string* error) const;
};

class MomentumObserver {
 public:
  // The model must pass ValidateModel and gamma > 0 finite: else throws InputError.
  MomentumObserver(const Model& model, double gamma, const MomentumObserverOptions& options = {});
  ~MomentumObserver();

  // Starts at t0 with r = 0 (tau_hat = 0). q, qd nq [m], [m/s]; u nu (CHECKed sizes).
  UpdateStatus Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                     const Eigen::VectorXd& u);
  UpdateStatus Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                      const Eigen::VectorXd& u);
  // Velocity not measured: qd from the FilteredDerivative of q (at rest at Reset, qd = 0).
  UpdateStatus Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u);
  UpdateStatus Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u);

  // Adds Psi_hat(q, u) to beta (the learned term of model (13), disturbance_observer.h's
  // ModelCorrection: the model's residual -K q - G + A u is off by Psi at steady state, a
  // static correction that carries over to model (1) unchanged), from the next sample on.
  // null removes it. CHECKs sizes (nq, nu).
  void SetModelCorrection(std::shared_ptr<ModelCorrection> correction);
  ModelCorrection* model_correction() const { return correction_.get(); }

  const Eigen::VectorXd& tau_hat() const { return r_; }  // [N], nq
  const Eigen::VectorXd& momentum() const { return p_; }  // p = B qd at the last sample
  // beta = A u - K q - D qd - G + C^T qd at the last sample [N].
  const Eigen::VectorXd& beta() const { return beta_; }
  // The filter's velocity (meaningful after the q-only overloads).
  const FilteredDerivative& velocity_filter() const { return filter_; }
  double t() const { return t_; }
  double gamma() const { return gamma_; }
  bool is_reset() const { return is_reset_; }
  int64_t accepted_steps() const { return accepted_steps_; }
  int nq() const { return nq_; }
  int nu() const { return nu_; }

  // C(q, qd)^T qd = Bdot qd - C qd [N] (one Jet pass for Bdot, CalcDynamicsTerms for
  // C qd). Allocation-free after the first call; uses the observer's workspace.
  void CalcCoriolisTransposeTerm(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                 Eigen::VectorXd* ctqd);

 private:
  // beta and p at (q, qd, u) into beta_new_, p_new_; false if non-finite.
  bool Evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& u);
  bool Finite(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
              const Eigen::VectorXd& u) const;

  Model model_;
  double gamma_;
  MomentumObserverOptions options_;
  int nq_, nu_;
  FilteredDerivative filter_;

  DynamicsWorkspace ws_;
  DynamicsTerms terms_;
  // Jet pass for Bdot.
  VectorX<ceres::Jet<double, 1>> qj_;
  KinematicsTpl<ceres::Jet<double, 1>> kinj_;
  std::vector<internal::SegmentMass<ceres::Jet<double, 1>>> segsj_, compj_;
  MatrixX<ceres::Jet<double, 1>> Bj_;

  bool is_reset_ = false;
  double t_ = 0.0;
  int64_t accepted_steps_ = 0;
  // State: p0, the integral S, last beta and r.
  Eigen::VectorXd p0_, S_, beta_, r_, p_;
  std::shared_ptr<ModelCorrection> correction_;
  Eigen::VectorXd psi_;
  // Scratch.
  Eigen::VectorXd beta_new_, p_new_, r_new_, S_new_, ctqd_, elastic_, tmp_, yf_, vf_;
};

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_MOMENTUM_OBSERVER_H_
