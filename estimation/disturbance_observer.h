#ifndef SOFTDOB_ESTIMATION_DISTURBANCE_OBSERVER_H_
#define SOFTDOB_ESTIMATION_DISTURBANCE_OBSERVER_H_

// The nominal disturbance observers of PCC robots, the paper's eq. (3), implemented once:
//     D qhat' = -K q - G(q) + A(q) u + c tau_hat,   c = 1 + gamma'/gamma^2
//     eta'    = f(eta, q, u)
//     tau_hat = gamma(eta, u) D (q - qhat)
// with a pluggable Filter f (filter.h) and GainFunction gamma (gain.h), gamma' by
// automatic differentiation. (The paper writes sum_x grad_x(gamma)/gamma^2 x' over
// x = eta, u, q; q' is not measured, so gamma has no q argument here.) Eq. (3) gives
// tau_hat' = gamma (tau_ext - tau_hat) on the quasi-static model (2) (Theorem 1), and the
// closed form (7) for constant tau_ext.
//
// Instances (factories below): eq. (11), constant gamma0; eq. (12), third-order filter
// with pole p and gamma = gamma0 / (2 (1 + ||w eta3||^2)), w = 10 in the paper.
//
// Eq. (12) as printed is NOT eq. (3) for that gamma. With gamma as above,
// grad_eta3(gamma) = -gamma0 w^2 eta3 / (1 + ||w eta3||^2)^2, so the correction from (3) is
//     c = 1 + gamma'/gamma^2 = 1 - (4 w^2 / gamma0) eta3^T eta3',
//     eta3' = p^3 (q - eta1) - p^2 eta2 - p eta3;
// the printed factor is 1 + w^2 gamma0 eta3^T eta3' / (1 + ||w eta3||^2)^2 = 1 - gamma':
// opposite sign, gamma0 in the numerator instead of 4/gamma0, and not divided by gamma^2.
// Implemented as printed it makes tau_hat spike by orders of magnitude during transients;
// here c is computed by autodiff from the gain itself, which gives the (3) form above
// (checked against it and against finite differences in the tests). The paper also
// prints qhat where qhat' is meant on the left of (11) and (12).
//
// Discretisation (samples at any, possibly irregular, interval dt > 0). Between samples
// q and u are linear (first-order hold, the default) or held at the new sample
// (zero-order hold). The qhat equation is linear in qhat:
//     qhat' = -k qhat + k q + D^-1 r,   r = -K q - G(q) + A(q) u,   k = c gamma,
// and is advanced by its exact solution with k frozen at a step value kbar:
//     qhat1 = e^{-kbar dt} qhat0 + dt [(phi1 - psi) h0 + psi h1],   h = kbar q + D^-1 r,
//     phi1(x) = (1 - e^{-x})/x,  psi(x) = (x - 1 + e^{-x})/x^2,  x = kbar dt
// (ZOH: qhat1 = e^{-x} qhat0 + dt phi1 h1), D^-1 through Cholesky factors computed once.
//  - Eq. (11): kbar = gamma0 > 0, so the update is unconditionally stable: qhat1 -> the
//    equilibrium q1 + D^-1 r1 / gamma0 as dt -> infinity, for every dt.
//  - Time-varying gamma: kbar = (k0 + k1)/2, the trapezoid of k = c gamma with c from
//    autodiff at both ends of the step (at t0+ with this step's u'). Since k = gamma + (ln gamma)', the exact
//    integral is int k = int gamma + ln(gamma1/gamma0). When the trapezoid's value of
//    int (ln gamma)' differs from ln(gamma1/gamma0) by more than
//    options.max_log_gain_mismatch (gamma varies too fast for the step: large dt, or a
//    step in u for a u-dependent gain), the step uses the exact identity instead,
//    kbar = (gamma0 + gamma1)/2 + ln(gamma1/gamma0)/dt, and counts a fallback.
//    Stability: for kbar >= 0 the map is non-expansive for every dt. kbar < 0 (gamma
//    falling faster than gamma^2, c < 0) is the continuous observer's own behaviour:
//    q - qhat grows by gamma0/gamma1 to keep tau_hat = gamma D (q - qhat) continuous;
//    the mismatch test bounds the step's growth factor by (gamma0/gamma1) e^{tol}, and
//    for eq. (12) gamma0/gamma1 <= 1 + ||w eta3||^2. No step size limit.
// The filter is advanced by its own exact discretisation (filter.h). The autodiff
// correction c also gives qhat' at each sample (Estimate::qhat_dot), the steady-state
// test of Algorithm 1.
//
// Online use: construct, Reset, then Update per sample. Update is allocation-free
// (tested with a counting operator new). Samples with NaN/inf, a non-increasing time, or
// giving a non-positive or non-finite gain or state are rejected with a status and leave
// the state untouched. RunObserver runs a whole log through the same Update.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "estimation/filter.h"
#include "estimation/gain.h"
#include "estimation/segment_blocks.h"
#include "problems/dynamics.h"
#include "problems/robot_model.h"

namespace softdob {

enum class SampleHold {
  kFirstOrder,  // q, u linear between samples (second-order accurate; default)
  kZeroOrder,   // q, u held at the new sample over the step (first-order accurate)
};

struct ObserverOptions {
  SampleHold hold = SampleHold::kFirstOrder;
  // Largest accepted |trapezoid of int (ln gamma)' - ln(gamma1/gamma0)| per step before
  // using the exact identity (see above). Dimensionless.
  double max_log_gain_mismatch = 1e-3;
  // Returns true when valid; else writes what is wrong.
  bool IsValid(std::string* error) const;
};

// An additive model correction Psi_hat(q, u) [N] (nq values), the learned observer's
// term of eqs. (13)/(14) (learned_observer.h): with one set, the observer integrates
//     D qhat' = -K q - G(q) + A(q) u + Psi_hat(q, u) + c tau_hat
// instead of eq. (3); everything else (gain, correction c, discretisation) is unchanged,
// so Theorem 1 holds for the model (13), tau_hat -> tau_ext + Psi - Psi_hat.
class ModelCorrection {
 public:
  virtual ~ModelCorrection() = default;
  virtual int nq() const = 0;
  virtual int nu() const = 0;
  // Writes Psi_hat(q, u) into psi (resized to nq). Should not allocate after the first
  // call. May throw (e.g. a GP's DataError for a non-finite q); the observer only calls
  // it with finite samples.
  virtual void Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& u, Eigen::VectorXd* psi) = 0;
};

enum class UpdateStatus {
  kOk,
  kNotReset,           // Update before Reset
  kNonFiniteSample,    // t, q or u has NaN or inf
  kNonIncreasingTime,  // t <= time of the last accepted sample
  kInvalidGain,        // gamma <= 0 or non-finite, or gamma' non-finite
  kNonFiniteState,     // the step would produce a non-finite state
};
const char* UpdateStatusName(UpdateStatus s);

// The observer's output at the last accepted sample.
struct Estimate {
  double t = 0.0;            // [s]
  Eigen::VectorXd tau_hat;   // nq, estimated tau_ext [N]
  Eigen::VectorXd qhat;      // nq [m]
  Eigen::VectorXd qhat_dot;  // nq, qhat' at t [m/s] (steady state: -> 0)
  Eigen::VectorXd eta;       // k, filter state
  double gamma = 0.0;        // [1/s]
  double gamma_dot = 0.0;    // [1/s^2]
  double correction = 1.0;   // c = 1 + gamma'/gamma^2
  double step_gain = 0.0;    // kbar used over the last step [1/s]
  bool used_exact_log_ratio = false;  // the last step used the fallback
};

class DisturbanceObserver {
 public:
  // The model must pass ValidateModel (CHECKed). filter->size() == gain->eta_size() and
  // gain->u_size() == model.nu() (CHECKed). Throws InputError on invalid options.
  DisturbanceObserver(const Model& model, std::unique_ptr<Filter> filter,
                      std::unique_ptr<GainFunction> gain, const ObserverOptions& options = {});

  // Starts at time t0 with qhat = q0 (tau_hat = 0) and eta at rest for (q0, u0).
  // The paper starts from qhat = 0, eta = 0 with q(0) = 0, the same thing.
  UpdateStatus Reset(double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& u0);
  // Starts from a given qhat0 (nq) and eta0 (k).
  UpdateStatus Reset(double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& u0,
                     const Eigen::VectorXd& qhat0, const Eigen::VectorXd& eta0);

  // Advances to the sample (t, q, u): q nq [m], u nu (CHECKed sizes). On kOk the
  // estimate is updated; on any other status nothing changes.
  UpdateStatus Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u);

  // Adds Psi_hat(q, u) to the model residual from the next Reset on (null removes it).
  // CHECKs sizes (nq, nu). The observer shares ownership (a trainer may update the
  // correction it points to between samples, Algorithm 1).
  void SetModelCorrection(std::shared_ptr<ModelCorrection> correction);
  ModelCorrection* model_correction() const { return correction_.get(); }

  const Estimate& estimate() const { return est_; }
  bool is_reset() const { return is_reset_; }
  const Model& model() const { return model_; }
  const Filter& filter() const { return *filter_; }
  const GainFunction& gain() const { return *gain_; }
  const ObserverOptions& options() const { return options_; }
  int nq() const { return nq_; }
  int nu() const { return nu_; }
  // Steps that used the exact log-ratio fallback since Reset.
  int64_t fallback_steps() const { return fallback_steps_; }
  int64_t accepted_steps() const { return accepted_steps_; }


 private:
  friend class DisturbanceObserverTestPeer;  // tests/estimation/observer_test.cc
  // s = D^-1 r(q, u), r = -K q - G(q) + A(q) u [+ Psi_hat(q, u) with a model
  // correction] (allocation-free).
  void CalcScaledResidual(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                          Eigen::VectorXd* s);
  // gamma, gamma' and c at (eta, q, u) with u' = u_dot; false if invalid.
  bool EvalGain(const Eigen::VectorXd& eta, const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                const Eigen::VectorXd& u_dot, double* gamma, double* gamma_dot, double* c);

  Model model_;
  std::unique_ptr<Filter> filter_;
  std::unique_ptr<GainFunction> gain_;
  ObserverOptions options_;
  int nq_, nu_, k_;
  SegmentBlockMatrix K_, D_;
  DynamicsWorkspace ws_;

  bool is_reset_ = false;
  Estimate est_;
  // State at the last accepted sample.
  Eigen::VectorXd q_prev_, u_prev_, s_prev_;
  int64_t fallback_steps_ = 0, accepted_steps_ = 0;
  // Scratch (sized once).
  Eigen::VectorXd eta_new_, eta_dot_, u_dot_, s_new_, qhat_new_, tmp_, tmp2_;
  Eigen::VectorXd G_;
  Eigen::MatrixXd A_;
  std::shared_ptr<ModelCorrection> correction_;
  Eigen::VectorXd psi_;
};

// Eq. (11): constant gain gamma0 > 0 [1/s] (the paper: 10).
std::unique_ptr<DisturbanceObserver> MakeConstantGainObserver(const Model& model, double gamma0,
                                                              const ObserverOptions& options = {});

// Eq. (12): ThirdOrderFilter with pole p [1/s] and DesensitizedGain with gamma0, weight w.
struct VariableGainParams {
  double gamma0 = 10.0;  // [1/s]
  double pole = 10.0;    // p [1/s]
  double weight = 10.0;  // w [s^2/m]
  bool IsValid(std::string* error) const;
};
std::unique_ptr<DisturbanceObserver> MakeVariableGainObserver(const Model& model,
                                                              const VariableGainParams& params,
                                                              const ObserverOptions& options = {});

// A whole log through Reset (row 0) and Update (rows 1..): t (N), q (N x nq), u (N x nu).
struct EstimateLog {
  Eigen::VectorXd t;           // N
  Eigen::MatrixXd tau_hat;     // N x nq (the last accepted estimate on rejected rows)
  Eigen::MatrixXd qhat;        // N x nq
  Eigen::VectorXd gamma;       // N
  Eigen::VectorXd correction;  // N
  std::vector<UpdateStatus> status;  // N
  int64_t rejected = 0;
  int64_t fallback_steps = 0;
};
EstimateLog RunObserver(DisturbanceObserver* observer, const Eigen::VectorXd& t,
                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& u);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_DISTURBANCE_OBSERVER_H_
