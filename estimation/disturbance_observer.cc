#include "estimation/disturbance_observer.h"

#include <glog/logging.h>

#include <cmath>
#include <utility>

#include "problems/errors.h"

namespace softdob {
namespace {

// phi1(x) = (1 - e^{-x}) / x, the ZOH weight; 1 at x = 0.
double Phi1(double x) {
  if (std::abs(x) < 1e-8) return 1.0 - 0.5 * x;
  return -std::expm1(-x) / x;
}

// psi(x) = (x - 1 + e^{-x}) / x^2, the FOH weight of the new sample; 1/2 at x = 0.
// Series below |x| = 1e-2 (the direct form loses ~eps/x^2 to cancellation; the series'
// first omitted term is x^5/5040 < 2e-15 there).
double Psi(double x) {
  if (std::abs(x) < 1e-2) {
    return 0.5 + x * (-1.0 / 6 + x * (1.0 / 24 + x * (-1.0 / 120 + x * (1.0 / 720))));
  }
  return (x + std::expm1(-x)) / (x * x);
}

}  // namespace

bool ObserverOptions::IsValid(std::string* error) const {
  if (!(max_log_gain_mismatch > 0) || !std::isfinite(max_log_gain_mismatch)) {
    *error = "max_log_gain_mismatch: must be positive and finite, got " +
             std::to_string(max_log_gain_mismatch);
    return false;
  }
  return true;
}

const char* UpdateStatusName(UpdateStatus s) {
  switch (s) {
    case UpdateStatus::kOk: return "ok";
    case UpdateStatus::kNotReset: return "not_reset";
    case UpdateStatus::kNonFiniteSample: return "non_finite_sample";
    case UpdateStatus::kNonIncreasingTime: return "non_increasing_time";
    case UpdateStatus::kInvalidGain: return "invalid_gain";
    case UpdateStatus::kNonFiniteState: return "non_finite_state";
  }
  return "unknown";
}

DisturbanceObserver::DisturbanceObserver(const Model& model, std::unique_ptr<Filter> filter,
                                         std::unique_ptr<GainFunction> gain,
                                         const ObserverOptions& options)
    : model_(model),
      filter_(std::move(filter)),
      gain_(std::move(gain)),
      options_(options),
      nq_(model.nq()),
      nu_(model.nu()),
      k_(filter_ ? filter_->size() : 0),
      K_(model, model.stiffness, false),
      D_(model, model.damping, true) {
  const std::string model_error = ValidateModel(model);
  CHECK(model_error.empty()) << "DisturbanceObserver: invalid model: " << model_error;
  CHECK(filter_ != nullptr);
  CHECK(gain_ != nullptr);
  CHECK_EQ(gain_->eta_size(), k_) << "gain eta size: expected " << k_ << ", got "
                                  << gain_->eta_size();
  CHECK_EQ(gain_->u_size(), nu_) << "gain u size: expected " << nu_ << ", got "
                                 << gain_->u_size();
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("", 0, "observer options", error);
  est_.tau_hat.setZero(nq_);
  est_.qhat.setZero(nq_);
  est_.qhat_dot.setZero(nq_);
  est_.eta.setZero(k_);
  q_prev_.setZero(nq_);
  u_prev_.setZero(nu_);
  s_prev_.setZero(nq_);
  eta_new_.setZero(k_);
  eta_dot_.setZero(k_);
  u_dot_.setZero(nu_);
  s_new_.setZero(nq_);
  qhat_new_.setZero(nq_);
  tmp_.setZero(nq_);
  tmp2_.setZero(nq_);
  G_.setZero(nq_);
  A_.setZero(nq_, nu_);
  // First calls size the workspace, so that Update allocates nothing.
  CalcScaledResidual(q_prev_, u_prev_, &s_prev_);
}

void DisturbanceObserver::CalcScaledResidual(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                             Eigen::VectorXd* s) {
  CalcGravityForces(model_, q, &ws_, &G_);
  CalcActuationMatrix(model_, q, &ws_, &A_);
  // r = -K q - G(q) + A(q) u, then s = D^-1 r
  MultiplyActuation(model_, A_, u, s);
  K_.Multiply(q, &tmp2_);
  *s -= tmp2_;
  *s -= G_;
  // Eq. (13): r += Psi_hat(q, u)
  if (correction_ != nullptr) {
    correction_->Calc(q, u, &psi_);
    *s += psi_;
  }
  D_.SolveInPlace(s);
}

void DisturbanceObserver::SetModelCorrection(std::shared_ptr<ModelCorrection> correction) {
  if (correction != nullptr) {
    CHECK_EQ(correction->nq(), nq_) << "model correction nq: expected " << nq_ << ", got "
                                    << correction->nq();
    CHECK_EQ(correction->nu(), nu_) << "model correction nu: expected " << nu_ << ", got "
                                    << correction->nu();
    psi_.setZero(nq_);
  }
  correction_ = std::move(correction);
}

bool DisturbanceObserver::EvalGain(const Eigen::VectorXd& eta, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& u, const Eigen::VectorXd& u_dot,
                                   double* gamma, double* gamma_dot, double* c) {
  filter_->CalcDerivative(eta, q, u, &eta_dot_);
  // gamma' = grad_eta(gamma) . eta' + grad_u(gamma) . u'  (one Jet<double, 1> pass)
  *gamma = gain_->Evaluate(eta.data(), u.data(), eta_dot_.data(), u_dot.data(), gamma_dot);
  if (!(*gamma > 0) || !std::isfinite(*gamma) || !std::isfinite(*gamma_dot)) return false;
  // Eq. (3): c = 1 + gamma' / gamma^2
  *c = 1.0 + *gamma_dot / (*gamma * *gamma);
  return std::isfinite(*c);
}

UpdateStatus DisturbanceObserver::Reset(double t0, const Eigen::VectorXd& q0,
                                        const Eigen::VectorXd& u0) {
  CHECK_EQ(q0.size(), nq_) << "q0: expected " << nq_ << ", got " << q0.size();
  CHECK_EQ(u0.size(), nu_) << "u0: expected " << nu_ << ", got " << u0.size();
  if (!std::isfinite(t0) || !q0.allFinite() || !u0.allFinite()) {
    return UpdateStatus::kNonFiniteSample;
  }
  filter_->CalcRestState(q0, u0, &eta_new_);
  return Reset(t0, q0, u0, q0, eta_new_);
}

UpdateStatus DisturbanceObserver::Reset(double t0, const Eigen::VectorXd& q0,
                                        const Eigen::VectorXd& u0, const Eigen::VectorXd& qhat0,
                                        const Eigen::VectorXd& eta0) {
  CHECK_EQ(q0.size(), nq_) << "q0: expected " << nq_ << ", got " << q0.size();
  CHECK_EQ(u0.size(), nu_) << "u0: expected " << nu_ << ", got " << u0.size();
  CHECK_EQ(qhat0.size(), nq_) << "qhat0: expected " << nq_ << ", got " << qhat0.size();
  CHECK_EQ(eta0.size(), k_) << "eta0: expected " << k_ << ", got " << eta0.size();
  if (!std::isfinite(t0) || !q0.allFinite() || !u0.allFinite() || !qhat0.allFinite() ||
      !eta0.allFinite()) {
    return UpdateStatus::kNonFiniteSample;
  }
  double gamma, gamma_dot, c;
  u_dot_.setZero();
  if (!EvalGain(eta0, q0, u0, u_dot_, &gamma, &gamma_dot, &c)) return UpdateStatus::kInvalidGain;
  CalcScaledResidual(q0, u0, &s_new_);
  if (!s_new_.allFinite()) return UpdateStatus::kNonFiniteState;
  // Commit.
  s_prev_ = s_new_;
  q_prev_ = q0;
  u_prev_ = u0;
  est_.t = t0;
  est_.qhat = qhat0;
  est_.eta = eta0;
  est_.gamma = gamma;
  est_.gamma_dot = gamma_dot;
  est_.correction = c;
  est_.step_gain = c * gamma;
  est_.used_exact_log_ratio = false;
  // tau_hat = gamma D (q - qhat)
  tmp_ = q0 - qhat0;
  D_.Multiply(tmp_, &est_.tau_hat);
  est_.tau_hat *= gamma;
  // qhat' = D^-1 r + c gamma (q - qhat)
  est_.qhat_dot = s_prev_ + (c * gamma) * tmp_;
  fallback_steps_ = 0;
  accepted_steps_ = 0;
  is_reset_ = true;
  return UpdateStatus::kOk;
}

UpdateStatus DisturbanceObserver::Update(double t, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& u) {
  CHECK_EQ(q.size(), nq_) << "q: expected " << nq_ << ", got " << q.size();
  CHECK_EQ(u.size(), nu_) << "u: expected " << nu_ << ", got " << u.size();
  if (!is_reset_) return UpdateStatus::kNotReset;
  if (!std::isfinite(t) || !q.allFinite() || !u.allFinite()) {
    return UpdateStatus::kNonFiniteSample;
  }
  if (!(t > est_.t)) return UpdateStatus::kNonIncreasingTime;
  const double dt = t - est_.t;
  const bool foh = options_.hold == SampleHold::kFirstOrder;

  // Filter: its own exact discretisation (q, u linear over the step; ZOH: held at q, u).
  if (foh) {
    filter_->Advance(dt, est_.eta, q_prev_, u_prev_, q, u, &eta_new_);
  } else {
    filter_->Advance(dt, est_.eta, q, u, q, u, &eta_new_);
  }
  // u' over the step (finite difference of the held samples; 0 under ZOH).
  if (foh) {
    u_dot_ = (u - u_prev_) / dt;
  } else {
    u_dot_.setZero();
  }
  double gamma1, gamma_dot1, c1;
  if (!EvalGain(eta_new_, q, u, u_dot_, &gamma1, &gamma_dot1, &c1)) {
    return UpdateStatus::kInvalidGain;
  }
  // k at the start of the step, t0+, with this step's u' (the inputs are piecewise linear,
  // so u' jumps at samples; using the previous step's slope would make the trapezoid
  // first-order for u-dependent gains).
  double gamma0, gamma_dot0, c0;
  if (!EvalGain(est_.eta, foh ? q_prev_ : q, foh ? u_prev_ : u, u_dot_, &gamma0, &gamma_dot0,
                &c0)) {
    return UpdateStatus::kInvalidGain;
  }
  const double k0 = c0 * gamma0;
  const double k1 = c1 * gamma1;

  // Effective gain over the step: trapezoid of k = c gamma (c from autodiff), or the exact
  // identity int k = int gamma + ln(gamma1/gamma0) when the trapezoid is not consistent
  // with it.
  double kbar = 0.5 * (k0 + k1);
  bool exact = false;
  if (gamma1 != gamma0 || gamma_dot0 != 0.0 || gamma_dot1 != 0.0) {
    const double log_ratio = std::log(gamma1 / gamma0);
    // trapezoid of (ln gamma)' = gamma'/gamma = k - gamma
    const double trapezoid = 0.5 * dt * ((k0 - gamma0) + (k1 - gamma1));
    if (std::abs(trapezoid - log_ratio) > options_.max_log_gain_mismatch) {
      kbar = 0.5 * (gamma0 + gamma1) + log_ratio / dt;
      exact = true;
    }
  }

  // s1 = D^-1 r(q1, u1)
  CalcScaledResidual(q, u, &s_new_);
  const double x = kbar * dt;
  const double decay = std::exp(-x);
  const double phi1 = Phi1(x);
  // qhat1 = e^{-x} qhat0 + dt [(phi1 - psi) h0 + psi h1], h = kbar q + D^-1 r  (FOH)
  // qhat1 = e^{-x} qhat0 + dt phi1 h1                                         (ZOH)
  if (foh) {
    const double psi = Psi(x);
    qhat_new_ = decay * est_.qhat + (dt * (phi1 - psi)) * (kbar * q_prev_ + s_prev_) +
                (dt * psi) * (kbar * q + s_new_);
  } else {
    qhat_new_ = decay * est_.qhat + (dt * phi1) * (kbar * q + s_new_);
  }
  // tau_hat = gamma D (q - qhat)
  tmp_ = q - qhat_new_;
  D_.Multiply(tmp_, &tmp2_);
  tmp2_ *= gamma1;
  if (!qhat_new_.allFinite() || !tmp2_.allFinite() || !s_new_.allFinite() ||
      !eta_new_.allFinite()) {
    return UpdateStatus::kNonFiniteState;
  }

  // Commit (swaps and copies into preallocated storage: no allocation).
  est_.tau_hat.swap(tmp2_);
  est_.qhat.swap(qhat_new_);
  est_.eta.swap(eta_new_);
  // qhat' = D^-1 r + c gamma (q - qhat)
  est_.qhat_dot = s_new_ + k1 * tmp_;
  s_prev_.swap(s_new_);
  q_prev_ = q;
  u_prev_ = u;
  est_.t = t;
  est_.gamma = gamma1;
  est_.gamma_dot = gamma_dot1;
  est_.correction = c1;
  est_.step_gain = kbar;
  est_.used_exact_log_ratio = exact;
  if (exact) ++fallback_steps_;
  ++accepted_steps_;
  return UpdateStatus::kOk;
}

bool VariableGainParams::IsValid(std::string* error) const {
  auto bad = [&](const char* name, double v) {
    *error = std::string(name) + ": must be positive and finite, got " + std::to_string(v);
    return false;
  };
  if (!(gamma0 > 0) || !std::isfinite(gamma0)) return bad("gamma0", gamma0);
  if (!(pole > 0) || !std::isfinite(pole)) return bad("p", pole);
  if (!(weight >= 0) || !std::isfinite(weight)) {
    *error = "weight: must be non-negative and finite, got " + std::to_string(weight);
    return false;
  }
  return true;
}

std::unique_ptr<DisturbanceObserver> MakeConstantGainObserver(const Model& model, double gamma0,
                                                              const ObserverOptions& options) {
  if (!(gamma0 > 0) || !std::isfinite(gamma0)) {
    throw InputError("", 0, "gamma0", "must be positive and finite, got " + std::to_string(gamma0));
  }
  auto gain = std::make_unique<AutoDiffGain<ConstantGain>>(
      ConstantGain{gamma0}, 0, model.nu(), "constant gamma0 = " + std::to_string(gamma0));
  return std::make_unique<DisturbanceObserver>(model, std::make_unique<NullFilter>(),
                                               std::move(gain), options);
}

std::unique_ptr<DisturbanceObserver> MakeVariableGainObserver(const Model& model,
                                                              const VariableGainParams& params,
                                                              const ObserverOptions& options) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("", 0, "variable gain", error);
  auto filter = std::make_unique<ThirdOrderFilter>(model.nq(), params.pole);
  DesensitizedGain g{params.gamma0, params.weight, model.nq(), filter->eta3_offset()};
  auto gain = std::make_unique<AutoDiffGain<DesensitizedGain>>(
      g, filter->size(), model.nu(),
      "eq. (12): gamma0 = " + std::to_string(params.gamma0) + ", p = " +
          std::to_string(params.pole) + ", w = " + std::to_string(params.weight));
  return std::make_unique<DisturbanceObserver>(model, std::move(filter), std::move(gain), options);
}

EstimateLog RunObserver(DisturbanceObserver* observer, const Eigen::VectorXd& t,
                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& u) {
  CHECK(observer != nullptr);
  const int n = static_cast<int>(t.size());
  CHECK_GE(n, 1);
  CHECK_EQ(q.rows(), n) << "q rows: expected " << n << ", got " << q.rows();
  CHECK_EQ(u.rows(), n) << "u rows: expected " << n << ", got " << u.rows();
  const int nq = observer->nq();
  EstimateLog log;
  log.t = t;
  log.tau_hat.setZero(n, nq);
  log.qhat.setZero(n, nq);
  log.gamma.setZero(n);
  log.correction.setZero(n);
  log.status.assign(n, UpdateStatus::kOk);
  Eigen::VectorXd qk = q.row(0).transpose(), uk = u.row(0).transpose();
  for (int k = 0; k < n; ++k) {
    qk = q.row(k).transpose();
    uk = u.row(k).transpose();
    const UpdateStatus s =
        (k == 0 || !observer->is_reset()) ? observer->Reset(t[k], qk, uk) : observer->Update(t[k], qk, uk);
    log.status[k] = s;
    if (s != UpdateStatus::kOk) ++log.rejected;
    const Estimate& e = observer->estimate();
    log.tau_hat.row(k) = e.tau_hat.transpose();
    log.qhat.row(k) = e.qhat.transpose();
    log.gamma[k] = e.gamma;
    log.correction[k] = e.correction;
  }
  log.fallback_steps = observer->fallback_steps();
  return log;
}

}  // namespace softdob
