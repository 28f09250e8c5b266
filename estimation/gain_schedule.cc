#include "estimation/gain_schedule.h"

#include <glog/logging.h>

#include <cmath>
#include <sstream>

#include "problems/dynamics.h"
#include "problems/internal/dynamics_impl.h"  // CalcMassMatrix for ceres::Jet<double, 4> (Gradient)
#include "problems/errors.h"

namespace softdob {

namespace {

bool Finite(double x) { return std::isfinite(x); }

}  // namespace

bool GainScheduleParams::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  auto positive = [&](double x, const char* name) {
    return Finite(x) && x > 0.0 ? true : fail(std::string(name) + " must be positive and "
                                                                  "finite, got " +
                                              std::to_string(x));
  };
  if (!positive(gamma0, "gamma0")) return false;
  if (!positive(pole, "pole")) return false;
  if (!(Finite(weight) && weight >= 0.0)) {
    return fail("weight must be >= 0 and finite, got " + std::to_string(weight));
  }
  if (!positive(force_scale, "force_scale")) return false;
  if (!positive(input_pole, "input_pole")) return false;
  if (!positive(input_scale, "input_scale")) return false;
  if (!(Finite(raise) && raise >= 0.0)) {
    return fail("raise must be >= 0 and finite, got " + std::to_string(raise));
  }
  if (!positive(velocity_scale, "velocity_scale")) return false;
  if (!(Finite(boost) && boost >= 0.0)) {
    return fail("boost must be >= 0 and finite, got " + std::to_string(boost));
  }
  return true;
}

std::string GainScheduleParams::Describe() const {
  std::ostringstream s;
  s.precision(6);
  s << "schedule: gamma0 = " << gamma0 << " 1/s, p = " << pole << " 1/s";
  if (desensitize) s << "; eq. (12) desensitize w = " << weight << " s^2/m";
  if (dynamic_force) s << "; dynamic force f_ref = " << force_scale << " N";
  if (quiet_input) {
    s << "; quiet input a = " << input_pole << " 1/s, u_ref = " << input_scale
      << ", raise = " << raise;
  }
  if (motion_boost) {
    s << "; motion boost v_ref = " << velocity_scale << " m/s, boost = " << boost
      << " (a = " << input_pole << " 1/s, u_ref = " << input_scale << ")";
  }
  if (!desensitize && !dynamic_force && !quiet_input && !motion_boost) {
    s << " (eq. (11), constant)";
  }
  return s.str();
}

GainScheduleParams PaperGains() {
  GainScheduleParams p;
  p.gamma0 = 10.0;
  p.pole = 10.0;
  p.desensitize = true;
  p.weight = 10.0;
  return p;
}

GainScheduleParams ConstantGains(double gamma0) {
  GainScheduleParams p;
  p.gamma0 = gamma0;
  p.desensitize = false;
  p.dynamic_force = false;
  p.quiet_input = false;
  p.motion_boost = false;
  return p;
}

ScheduleFilter::ScheduleFilter(int nq, int nu, double pole, double input_pole)
    : nq_(nq), nu_(nu), a_(input_pole), third_(nq, pole), e0_(3 * nq), e1_(3 * nq) {
  CHECK_GE(nu, 0);
  CHECK(input_pole > 0 && std::isfinite(input_pole))
      << "ScheduleFilter: input pole must be positive, got " << input_pole;
}

void ScheduleFilter::CalcRestState(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                   Eigen::VectorXd* eta) const {
  CHECK_EQ(q.size(), nq_) << "q: expected " << nq_ << ", got " << q.size();
  CHECK_EQ(u.size(), nu_) << "u: expected " << nu_ << ", got " << u.size();
  eta->setZero(size());
  eta->head(nq_) = q;
  eta->tail(nu_) = u;
}

void ScheduleFilter::CalcDerivative(const Eigen::VectorXd& eta, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& u, Eigen::VectorXd* eta_dot) const {
  DCHECK_EQ(eta.size(), size());
  eta_dot->resize(size());
  const double p = third_.pole(), p2 = p * p, p3 = p2 * p;
  const auto e1 = eta.segment(0, nq_);
  const auto e2 = eta.segment(nq_, nq_);
  const auto e3 = eta.segment(2 * nq_, nq_);
  // Eq. (12): eta' = [[-p, 0, 0], [-p^2, -p, 0], [-p^3, -p^2, -p]] eta + [p, p^2, p^3] q
  eta_dot->segment(0, nq_) = p * (q - e1);
  eta_dot->segment(nq_, nq_) = p2 * (q - e1) - p * e2;
  eta_dot->segment(2 * nq_, nq_) = p3 * (q - e1) - p2 * e2 - p * e3;
  // v' = a (u - v)
  eta_dot->tail(nu_) = a_ * (u - eta.tail(nu_));
}

void ScheduleFilter::Advance(double dt, const Eigen::VectorXd& eta0, const Eigen::VectorXd& q0,
                             const Eigen::VectorXd& u0, const Eigen::VectorXd& q1,
                             const Eigen::VectorXd& u1, Eigen::VectorXd* eta1) {
  DCHECK_GT(dt, 0.0);
  DCHECK_EQ(eta0.size(), size());
  e0_ = eta0.head(3 * nq_);
  third_.Advance(dt, e0_, q0, u0, q1, u1, &e1_);
  eta1->resize(size());
  eta1->head(3 * nq_) = e1_;
  const double x = a_ * dt;
  const double em = std::exp(-x);
  // 1 - (1 - e^-x)/x, by its series for small x (cancellation).
  const double lin = x < 1e-4 ? x / 2.0 - x * x / 6.0 : 1.0 - (1.0 - em) / x;
  // v(t0 + dt), exact for u linear over the step
  eta1->tail(nu_) = em * eta0.tail(nu_) + (1.0 - em) * u0 + lin * (u1 - u0);
}

template <typename T>
T ScheduleGain::operator()(const T* eta, const T* u) const {
  const GainScheduleParams& p = params;
  T g(p.gamma0);
  const T* eta3 = eta + 2 * nq;
  if (p.desensitize) {
    T s2(0.0);
    for (int i = 0; i < nq; ++i) s2 += eta3[i] * eta3[i];
    // Eq. (12): gamma0 / (2 (1 + ||w eta3||^2))
    g = g * T(0.5) / (T(1.0) + T(p.weight * p.weight) * s2);
  }
  if (p.dynamic_force) {
    VectorX<T> q1(nq), qdd(nq);
    for (int i = 0; i < nq; ++i) {
      q1[i] = eta[i];
      qdd[i] = eta3[i];
    }
    MatrixX<T> B;
    CalcMassMatrix<T, double>(model, q1, &B);
    const VectorX<T> f = B * qdd;
    // 1 / (1 + ||B(eta1) eta3||^2 / f_ref^2)
    g = g / (T(1.0) + f.squaredNorm() / T(p.force_scale * p.force_scale));
  }
  if (p.quiet_input) {
    const T* v = eta + 3 * nq;
    T s2(0.0);
    for (int i = 0; i < nu; ++i) s2 += (u[i] - v[i]) * (u[i] - v[i]);
    // 1 + r / (1 + ||u - v||^2 / u_ref^2)
    g = g * (T(1.0) + T(p.raise) / (T(1.0) + s2 / T(p.input_scale * p.input_scale)));
  }
  if (p.motion_boost) {
    const T* eta2 = eta + nq;
    const T* v = eta + 3 * nq;
    T w2(0.0), du2(0.0);
    for (int i = 0; i < nq; ++i) w2 += eta2[i] * eta2[i];
    for (int i = 0; i < nu; ++i) du2 += (u[i] - v[i]) * (u[i] - v[i]);
    const T s = w2 / T(p.velocity_scale * p.velocity_scale);
    // 1 + b (s / (1 + s)) / (1 + ||u - v||^2 / u_ref^2)
    g = g * (T(1.0) + T(p.boost) * s / (T(1.0) + s) /
                          (T(1.0) + du2 / T(p.input_scale * p.input_scale)));
  }
  return g;
}

template class AutoDiffGain<ScheduleGain>;

std::unique_ptr<DisturbanceObserver> MakeScheduleObserver(const Model& model,
                                                          const GainScheduleParams& params,
                                                          const ObserverOptions& options) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("", 0, "gain schedule", error);
  const int nq = model.nq(), nu = model.nu();
  auto filter = std::make_unique<ScheduleFilter>(nq, nu, params.pole, params.input_pole);
  ScheduleGain g{params, model, nq, nu};
  auto gain = std::make_unique<AutoDiffGain<ScheduleGain>>(g, filter->size(), nu,
                                                           params.Describe());
  return std::make_unique<DisturbanceObserver>(model, std::move(filter), std::move(gain), options);
}

}  // namespace softdob
