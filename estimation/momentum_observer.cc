#include "estimation/momentum_observer.h"

#include <glog/logging.h>

#include <cmath>
#include <string>
#include <utility>

#include "problems/errors.h"
// The templated mass-matrix pass, instantiated here for ceres::Jet<double, 1> with this
// observer's own workspace (CalcMassMatrix<Jet> would allocate its scratch per call).
#include "problems/internal/dynamics_impl.h"

namespace softdob {

using Jet1 = ceres::Jet<double, 1>;

namespace {

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

// exp(M) for a 4x4 matrix by scaling and squaring with a degree-18 Taylor polynomial
// (|M / 2^s|_1 <= 1/4: truncation error < 0.25^19 / 19! ~ 1e-28 relative before
// squaring). Fixed size: no allocation.
Eigen::Matrix4d Expm4(const Eigen::Matrix4d& m) {
  const double norm = m.cwiseAbs().colwise().sum().maxCoeff();
  int s = 0;
  if (norm > 0.25) s = static_cast<int>(std::ceil(std::log2(norm / 0.25)));
  const Eigen::Matrix4d a = m / std::ldexp(1.0, s);
  Eigen::Matrix4d e = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d term = Eigen::Matrix4d::Identity();
  for (int k = 1; k <= 18; ++k) {
    term = (term * a) / static_cast<double>(k);
    e += term;
  }
  for (int i = 0; i < s; ++i) e = (e * e).eval();
  return e;
}

}  // namespace

bool FilteredDerivativeOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(bandwidth) && bandwidth > 0)) {
    *error = "bandwidth must be positive and finite [rad/s], got " + std::to_string(bandwidth);
    return false;
  }
  if (!(std::isfinite(zeta) && zeta > 0)) {
    *error = "zeta must be positive and finite, got " + std::to_string(zeta);
    return false;
  }
  return true;
}

FilteredDerivative::FilteredDerivative(int n, const FilteredDerivativeOptions& options)
    : options_(options), n_(n) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("", 0, "velocity filter", error);
  CHECK_GE(n, 0);
  q_.setZero(n);
  y_.setZero(n);
  v_.setZero(n);
}

void FilteredDerivative::Reset(double t0, const Eigen::VectorXd& q0) {
  CHECK_EQ(q0.size(), n_);
  t_ = t0;
  q_ = q0;
  y_ = q0;
  v_.setZero();
  is_reset_ = true;
}

void FilteredDerivative::StepMatrices(double dt) const {
  if (dt == cached_dt_) return;
  // z = (y, v, q, s): y' = v, v' = -w^2 y - 2 zeta w v + w^2 q, q' = s, s' = 0,
  // the exact solution for q linear over the step (s = (q1 - q0)/dt).
  const double w = options_.bandwidth, z = options_.zeta;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = -w * w;
  m(1, 1) = -2.0 * z * w;
  m(1, 2) = w * w;
  m(2, 3) = 1.0;
  const Eigen::Matrix4d e = Expm4(m * dt);
  phi_ = e.block<2, 2>(0, 0);
  // x1 = Phi x0 + E_q q0 + E_s (q1 - q0)/dt
  g1_ = e.block<2, 1>(0, 3) / dt;
  g0_ = e.block<2, 1>(0, 2) - g1_;
  cached_dt_ = dt;
}

void FilteredDerivative::Peek(double t, const Eigen::VectorXd& q, Eigen::VectorXd* y,
                              Eigen::VectorXd* qd) const {
  CHECK(is_reset_) << "FilteredDerivative: Update before Reset";
  CHECK_EQ(q.size(), n_);
  const double dt = t - t_;
  CHECK_GT(dt, 0.0) << "FilteredDerivative: non-increasing time";
  StepMatrices(dt);
  y->resize(n_);
  qd->resize(n_);
  for (int i = 0; i < n_; ++i) {
    const double y0 = y_[i], v0 = v_[i];
    (*y)[i] = phi_(0, 0) * y0 + phi_(0, 1) * v0 + g0_[0] * q_[i] + g1_[0] * q[i];
    (*qd)[i] = phi_(1, 0) * y0 + phi_(1, 1) * v0 + g0_[1] * q_[i] + g1_[1] * q[i];
  }
}

void FilteredDerivative::Set(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& y,
                             const Eigen::VectorXd& qd) {
  CHECK_EQ(q.size(), n_);
  CHECK_EQ(y.size(), n_);
  CHECK_EQ(qd.size(), n_);
  t_ = t;
  q_ = q;
  y_ = y;
  v_ = qd;
  is_reset_ = true;
}

void FilteredDerivative::Update(double t, const Eigen::VectorXd& q) {
  Eigen::VectorXd& y = y_;  // in place: each element is read before it is written
  Eigen::VectorXd& v = v_;
  CHECK(is_reset_) << "FilteredDerivative: Update before Reset";
  CHECK_EQ(q.size(), n_);
  const double dt = t - t_;
  CHECK_GT(dt, 0.0) << "FilteredDerivative: non-increasing time";
  StepMatrices(dt);
  for (int i = 0; i < n_; ++i) {
    const double y0 = y[i], v0 = v[i];
    y[i] = phi_(0, 0) * y0 + phi_(0, 1) * v0 + g0_[0] * q_[i] + g1_[0] * q[i];
    v[i] = phi_(1, 0) * y0 + phi_(1, 1) * v0 + g0_[1] * q_[i] + g1_[1] * q[i];
  }
  q_ = q;
  t_ = t;
}

bool MomentumObserverOptions::IsValid(std::string* error) const {
  return velocity_filter.IsValid(error);
}

MomentumObserver::MomentumObserver(const Model& model, double gamma,
                                   const MomentumObserverOptions& options)
    : model_(model),
      gamma_(gamma),
      options_(options),
      nq_(model.nq()),
      nu_(model.nu()),
      filter_(model.nq(), options.velocity_filter) {
  const std::string model_error = ValidateModel(model_);
  if (!model_error.empty()) throw InputError("", 0, "model", model_error);
  if (!(std::isfinite(gamma) && gamma > 0)) {
    throw InputError("", 0, "gamma", "must be positive and finite [1/s], got " +
                                          std::to_string(gamma));
  }
  for (Eigen::VectorXd* v : {&p0_, &S_, &beta_, &r_, &p_, &beta_new_, &p_new_, &r_new_, &S_new_,
                             &ctqd_, &elastic_, &tmp_, &yf_, &vf_}) {
    v->setZero(nq_);
  }
  qj_.resize(nq_);
  terms_.B.setZero(nq_, nq_);
  terms_.Cqd.setZero(nq_);
  terms_.G.setZero(nq_);
  terms_.A.setZero(nq_, nu_);
}

MomentumObserver::~MomentumObserver() = default;

void MomentumObserver::SetModelCorrection(std::shared_ptr<ModelCorrection> correction) {
  if (correction) {
    CHECK_EQ(correction->nq(), nq_) << "model correction";
    CHECK_EQ(correction->nu(), nu_) << "model correction";
  }
  correction_ = std::move(correction);
  psi_.setZero(nq_);
}

void MomentumObserver::CalcCoriolisTransposeTerm(const Eigen::VectorXd& q,
                                                 const Eigen::VectorXd& qd,
                                                 Eigen::VectorXd* ctqd) {
  CHECK_EQ(q.size(), nq_);
  CHECK_EQ(qd.size(), nq_);
  CalcDynamicsTerms(model_, q, qd, &ws_, &terms_);
  // Bdot = dB/dt along qd: B at q + eps qd with Jets.
  for (int i = 0; i < nq_; ++i) {
    qj_[i] = Jet1(q[i]);
    qj_[i].v[0] = qd[i];
  }
  internal::CalcMassMoments(model_, qj_, &kinj_, &segsj_, &compj_);
  internal::AssembleMassMatrix(model_, kinj_.twist, segsj_, compj_, &Bj_);
  ctqd->resize(nq_);
  for (int i = 0; i < nq_; ++i) {
    double s = 0.0;
    for (int j = 0; j < nq_; ++j) s += Bj_(i, j).v[0] * qd[j];
    (*ctqd)[i] = s - terms_.Cqd[i];  // C^T qd = Bdot qd - C qd
  }
}

bool MomentumObserver::Evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& u) {
  CalcCoriolisTransposeTerm(q, qd, &ctqd_);  // also fills terms_ (B, C qd, G, A)
  // Elastic forces: K q plus the stiffening terms (as CalcElasticForces, without its
  // allocating product).
  elastic_.noalias() = model_.stiffness * q;
  for (int i = 0; i < model_.num_segments(); ++i) {
    const auto& seg = model_.segments[i];
    if (seg.stiffening == 0.0) continue;
    const int a = model_.offset(i);
    const double d = seg.radius;
    const double theta2 = (q[a] * q[a] + q[a + 1] * q[a + 1]) / (d * d);
    const double k = model_.stiffness(a, a) * seg.stiffening * theta2;
    elastic_[a] += k * q[a];
    elastic_[a + 1] += k * q[a + 1];
  }
  beta_new_.noalias() = terms_.A * u;
  tmp_.noalias() = model_.damping * qd;
  beta_new_ += ctqd_ - elastic_ - tmp_ - terms_.G;
  if (correction_) {
    correction_->Calc(q, u, &psi_);
    beta_new_ += psi_;
  }
  p_new_.noalias() = terms_.B * qd;
  return AllFinite(beta_new_) && AllFinite(p_new_);
}

bool MomentumObserver::Finite(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                              const Eigen::VectorXd& u) const {
  return std::isfinite(t) && AllFinite(q) && AllFinite(qd) && AllFinite(u);
}

UpdateStatus MomentumObserver::Reset(double t, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& qd, const Eigen::VectorXd& u) {
  CHECK_EQ(q.size(), nq_) << "q";
  CHECK_EQ(qd.size(), nq_) << "qd";
  CHECK_EQ(u.size(), nu_) << "u";
  if (!Finite(t, q, qd, u)) return UpdateStatus::kNonFiniteSample;
  if (!Evaluate(q, qd, u)) return UpdateStatus::kNonFiniteState;
  t_ = t;
  p0_ = p_new_;
  p_ = p_new_;
  beta_ = beta_new_;
  S_.setZero();
  r_.setZero();
  accepted_steps_ = 0;
  is_reset_ = true;
  // The filter starts on (q, qd): the q-only Update can follow either Reset.
  filter_.Set(t, q, q, qd);
  return UpdateStatus::kOk;
}

UpdateStatus MomentumObserver::Update(double t, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& qd, const Eigen::VectorXd& u) {
  CHECK_EQ(q.size(), nq_) << "q";
  CHECK_EQ(qd.size(), nq_) << "qd";
  CHECK_EQ(u.size(), nu_) << "u";
  if (!is_reset_) return UpdateStatus::kNotReset;
  if (!Finite(t, q, qd, u)) return UpdateStatus::kNonFiniteSample;
  if (!(t > t_)) return UpdateStatus::kNonIncreasingTime;
  if (!Evaluate(q, qd, u)) return UpdateStatus::kNonFiniteState;
  const double half = 0.5 * (t - t_);
  // Implicit trapezoid (Tustin) in r, see the header.
  r_new_ = (gamma_ / (1.0 + gamma_ * half)) *
           (p_new_ - p0_ - S_ - half * (beta_ + r_ + beta_new_));
  S_new_ = S_ + half * (beta_ + r_ + beta_new_ + r_new_);
  if (!AllFinite(r_new_) || !AllFinite(S_new_)) return UpdateStatus::kNonFiniteState;
  r_.swap(r_new_);
  S_.swap(S_new_);
  beta_.swap(beta_new_);
  p_.swap(p_new_);
  t_ = t;
  ++accepted_steps_;
  return UpdateStatus::kOk;
}

UpdateStatus MomentumObserver::Reset(double t, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& u) {
  vf_.setZero();  // at rest
  return Reset(t, q, vf_, u);
}

UpdateStatus MomentumObserver::Update(double t, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& u) {
  CHECK_EQ(q.size(), nq_) << "q";
  CHECK_EQ(u.size(), nu_) << "u";
  if (!is_reset_) return UpdateStatus::kNotReset;
  if (!std::isfinite(t) || !AllFinite(q) || !AllFinite(u)) return UpdateStatus::kNonFiniteSample;
  if (!(t > t_)) return UpdateStatus::kNonIncreasingTime;
  filter_.Peek(t, q, &yf_, &vf_);
  const UpdateStatus s = Update(t, q, vf_, u);
  if (s == UpdateStatus::kOk) filter_.Set(t, q, yf_, vf_);
  return s;
}

}  // namespace softdob
