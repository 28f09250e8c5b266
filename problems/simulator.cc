#include "problems/simulator.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <algorithm>
#include <memory>
#include <random>

#include "problems/dynamics.h"
#include "problems/kinematics.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace softdob {
namespace {

// Right-hand side of eq. (1) as a first-order system, with two extra states that
// integrate the dissipated power qd^T D qd and the external power qd^T (A u + tau_ext),
// so energy balances are checked to integrator tolerance.
class Dynamics {
 public:
  explicit Dynamics(const Scenario& sc) : sc_(sc), m_(sc.model), nq_(m_.nq()), nu_(m_.nu()) {}

  int size() const { return 2 * nq_ + 2; }

  // Loads at (t, q, qd): total tau_ext, total Cartesian force and weighted point.
  void CalcLoads(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                 Eigen::VectorXd* tau, Eigen::Vector3d* f_total, Eigen::Vector3d* p_weighted) {
    tau->setZero(nq_);
    if (sc_.tau_ext) {
      const Eigen::VectorXd t_cfg = sc_.tau_ext(t);
      CHECK_EQ(t_cfg.size(), nq_) << "scenario tau_ext(t): expected " << nq_ << ", got "
                                  << t_cfg.size();
      *tau += t_cfg;
    }
    forces_.clear();
    for (const PointLoad& pl : sc_.point_loads) forces_.push_back({pl.segment, pl.s, pl.force(t)});
    if (!sc_.contacts.empty()) {
      CalcKinematics(m_, q, &ws_.kin);
      CalcContactForces(t, m_, q, qd, ws_.kin, sc_.contacts, &forces_);
    }
    f_total->setZero();
    p_weighted->setZero();
    if (forces_.empty()) return;
    CalcKinematics(m_, q, &ws_.kin);
    *tau += CalcGeneralizedForce(m_, q, ws_.kin, forces_);
    double wsum = 0.0;
    for (const BodyForce& f : forces_) {
      *f_total += f.force;
      const double w = f.force.norm();
      *p_weighted += w * CalcBodyPoint(m_, q, ws_.kin, f.segment, f.s);
      wsum += w;
    }
    if (wsum > 0) *p_weighted /= wsum;
  }

  Eigen::VectorXd Input(double t) const {
    if (!sc_.input) return Eigen::VectorXd::Zero(nu_);
    Eigen::VectorXd u = sc_.input(t);
    CHECK_EQ(u.size(), nu_) << "scenario input(t): expected " << nu_ << ", got " << u.size();
    return u;
  }

  void Eval(double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
    const Eigen::VectorXd q = y.head(nq_);
    const Eigen::VectorXd qd = y.segment(nq_, nq_);
    Eigen::VectorXd tau;
    Eigen::Vector3d f, p;
    CalcLoads(t, q, qd, &tau, &f, &p);
    const Eigen::VectorXd u = Input(t);
    CalcDynamicsTerms(m_, q, qd, &ws_, &terms_);
    const Eigen::VectorXd drive = terms_.A * u + tau;
    // B qdd = A u + tau_ext - C qd - K q - D qd - G
    CalcElasticForces(m_, q, &elastic_);
    const Eigen::VectorXd rhs = drive - terms_.Cqd - elastic_ - m_.damping * qd - terms_.G;
    dy->resize(size());
    dy->head(nq_) = qd;
    dy->segment(nq_, nq_) = terms_.B.llt().solve(rhs);
    (*dy)[2 * nq_] = qd.dot(m_.damping * qd);
    (*dy)[2 * nq_ + 1] = qd.dot(drive);
  }

 private:
  const Scenario& sc_;
  const Model& m_;
  const int nq_, nu_;
  DynamicsWorkspace ws_;
  DynamicsTerms terms_;
  Eigen::VectorXd elastic_;
  std::vector<BodyForce> forces_;
};

// Dormand-Prince 5(4) tableau.
constexpr double kC[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
constexpr double kA[7][6] = {
    {},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
// 5th-order weights (= row 6 of A, FSAL) minus 4th-order weights: the error estimate.
constexpr double kE[7] = {71.0 / 57600,      0, -71.0 / 16695, 71.0 / 1920,
                          -17253.0 / 339200, 22.0 / 525, -1.0 / 40};

class Integrator45 {
 public:
  Integrator45(Dynamics* f, const SimulationOptions& o) : f_(f), o_(o), k_(7) {}

  // Forgets the FSAL derivative (it is stale after a discontinuity).
  void Restart() { have_k1_ = false; }

  // Advances y from t to t_end; returns false (with a reason) on failure.
  bool Advance(double* t, double t_end, Eigen::VectorXd* y, int64_t* steps, int64_t* rejected,
               std::string* error) {
    const int n = static_cast<int>(y->size());
    if (!have_k1_) {
      f_->Eval(*t, *y, &k_[0]);
      have_k1_ = true;
      h_ = std::min(o_.max_step, 1e-4);
    }
    Eigen::VectorXd ytmp(n), ynew(n), err(n);
    while (*t < t_end - 1e-14 * std::max(1.0, std::abs(t_end))) {
      double h = std::min({h_, o_.max_step, t_end - *t});
      bool last = (h == t_end - *t);
      for (int s = 1; s < 7; ++s) {
        ytmp = *y;
        for (int j = 0; j < s; ++j) {
          if (kA[s][j] != 0) ytmp += h * kA[s][j] * k_[j];
        }
        f_->Eval(*t + kC[s] * h, ytmp, &k_[s]);
      }
      ynew = ytmp;  // stage 7 point is the 5th-order solution (FSAL)
      err.setZero();
      for (int s = 0; s < 7; ++s) {
        if (kE[s] != 0) err += h * kE[s] * k_[s];
      }
      double e2 = 0;
      for (int i = 0; i < n; ++i) {
        const double sc = o_.abs_tol + o_.rel_tol * std::max(std::abs((*y)[i]), std::abs(ynew[i]));
        e2 += (err[i] / sc) * (err[i] / sc);
      }
      const double e = std::sqrt(e2 / n);
      if (!std::isfinite(e)) {
        h_ = h * 0.1;
        ++*rejected;
        if (h_ < 1e-12) {
          *error = "integration diverged (non-finite state) at t = " + std::to_string(*t);
          return false;
        }
        continue;
      }
      if (e <= 1.0) {
        *t = last ? t_end : *t + h;
        *y = ynew;
        k_[0] = k_[6];
        ++*steps;
        // PI step control (Hairer II.4, beta = 0.04).
        const double fac = 0.9 * std::pow(std::max(e, 1e-10), -0.2 + 0.04 * 0.75) *
                           std::pow(std::max(e_old_, 1e-4), 0.04);
        e_old_ = std::max(e, 1e-4);
        const double grow = std::clamp(fac, 0.2, 5.0);
        // A shortened last step must not shrink the step used afterwards.
        if (!last || h == h_) h_ = h * grow;
      } else {
        h_ = h * std::max(0.2, 0.9 * std::pow(e, -0.2));
        ++*rejected;
      }
      if (h_ < 1e-12) {
        *error = "step size underflow at t = " + std::to_string(*t);
        return false;
      }
    }
    return true;
  }

 private:
  Dynamics* f_;
  const SimulationOptions& o_;
  std::vector<Eigen::VectorXd> k_;
  bool have_k1_ = false;
  double h_ = 1e-4;
  double e_old_ = 1e-4;
};

bool AdvanceRk4(Dynamics* f, double step, double* t, double t_end, Eigen::VectorXd* y,
                int64_t* steps, std::string* error) {
  Eigen::VectorXd k1, k2, k3, k4;
  while (*t < t_end - 1e-14 * std::max(1.0, std::abs(t_end))) {
    const double h = std::min(step, t_end - *t);
    f->Eval(*t, *y, &k1);
    f->Eval(*t + h / 2, *y + h / 2 * k1, &k2);
    f->Eval(*t + h / 2, *y + h / 2 * k2, &k3);
    f->Eval(*t + h, *y + h * k3, &k4);
    *y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    *t = (h == t_end - *t) ? t_end : *t + h;
    ++*steps;
    if (!y->allFinite()) {
      *error = "RK4 diverged at t = " + std::to_string(*t) + " (step " + std::to_string(step) +
               " s too large for this stiff problem?)";
      return false;
    }
  }
  return true;
}

// SUNDIALS CVODE, BDF with a dense direct linear solver and its difference-quotient
// Jacobian: the stiff integrator (docs/model.md, Integrators). Each sample time is a stop time, so
// input and load steps placed on sample times are never stepped across.
class CvodeIntegrator {
 public:
  CvodeIntegrator(Dynamics* f, const SimulationOptions& o, const Eigen::VectorXd& y0)
      : f_(f), n_(static_cast<int>(y0.size())) {
    CHECK_EQ(SUNContext_Create(nullptr, &ctx_), 0);
    y_ = N_VNew_Serial(n_, ctx_);
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y_), n_) = y0;
    mem_ = CVodeCreate(CV_BDF, ctx_);
    CHECK(mem_ != nullptr);
    CHECK_EQ(CVodeInit(mem_, &CvodeIntegrator::Rhs, 0.0, y_), CV_SUCCESS);
    CHECK_EQ(CVodeSetUserData(mem_, this), CV_SUCCESS);
    CHECK_EQ(CVodeSStolerances(mem_, o.rel_tol, o.abs_tol), CV_SUCCESS);
    A_ = SUNDenseMatrix(n_, n_, ctx_);
    ls_ = SUNLinSol_Dense(y_, A_, ctx_);
    CHECK_EQ(CVodeSetLinearSolver(mem_, ls_, A_), CV_SUCCESS);
    CHECK_EQ(CVodeSetMaxStep(mem_, o.max_step), CV_SUCCESS);
    CHECK_EQ(CVodeSetMaxNumSteps(mem_, 1000000), CV_SUCCESS);
  }
  ~CvodeIntegrator() {
    CVodeFree(&mem_);
    SUNLinSolFree(ls_);
    SUNMatDestroy(A_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // Restarts the method at (t, y): after a discontinuity in u or the loads the BDF history
  // would otherwise drive the error test to failure.
  void Restart(double t, const Eigen::VectorXd& y) {
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y_), n_) = y;
    CHECK_EQ(CVodeReInit(mem_, t, y_), CV_SUCCESS);
  }

  bool Advance(double* t, double t_end, Eigen::VectorXd* y, int64_t* steps, int64_t* rejected,
               std::string* error) {
    CVodeSetStopTime(mem_, t_end);
    int flag = CVode(mem_, t_end, y_, t, CV_NORMAL);
    if (flag == CV_ERR_FAILURE || flag == CV_CONV_FAILURE) {
      // An unannounced discontinuity: restart once from where we stopped.
      LOG(WARNING) << "CVODE: " << CVodeGetReturnFlagName(flag) << " at t = " << *t
                   << " (a discontinuity not listed in Scenario::breakpoints?); restarting";
      CHECK_EQ(CVodeReInit(mem_, *t, y_), CV_SUCCESS);
      CVodeSetStopTime(mem_, t_end);
      flag = CVode(mem_, t_end, y_, t, CV_NORMAL);
    }
    *y = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y_), n_);
    long int nst = 0, netf = 0;
    CVodeGetNumSteps(mem_, &nst);
    CVodeGetNumErrTestFails(mem_, &netf);
    *steps = nst;
    *rejected = netf;
    if (flag < 0) {
      *error = std::string("CVODE failed (") + CVodeGetReturnFlagName(flag) + ") at t = " +
               std::to_string(*t);
      return false;
    }
    return true;
  }

 private:
  static int Rhs(sunrealtype t, N_Vector y, N_Vector dy, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    const Eigen::Map<const Eigen::VectorXd> ym(N_VGetArrayPointer(y), self->n_);
    self->yy_ = ym;
    self->f_->Eval(t, self->yy_, &self->dy_);
    if (!self->dy_.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(dy), self->n_) = self->dy_;
    return 0;
  }

  Dynamics* f_;
  int n_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  Eigen::VectorXd yy_, dy_;
};

}  // namespace

const char* IntegratorName(Integrator i) {
  switch (i) {
    case Integrator::kRk4:
      return "rk4";
    case Integrator::kDormandPrince45:
      return "dopri5";
    case Integrator::kCvodeBdf:
      return "cvode";
  }
  return "?";
}

bool ParseIntegrator(const std::string& name, Integrator* out) {
  for (Integrator i : {Integrator::kRk4, Integrator::kDormandPrince45, Integrator::kCvodeBdf}) {
    if (name == IntegratorName(i)) {
      *out = i;
      return true;
    }
  }
  return false;
}

std::string SimulationOptions::Validate() const {
  if (!(duration > 0)) return "duration: must be positive";
  if (!(sample_period > 0)) return "sample_period: must be positive";
  if (!(rk4_step > 0)) return "rk4_step: must be positive";
  if (!(rel_tol > 0) || !(abs_tol > 0)) return "rel_tol, abs_tol: must be positive";
  if (!(max_step > 0)) return "max_step: must be positive";
  if (!(q_noise_std >= 0)) return "q_noise_std: must be non-negative";
  return "";
}

SimulationLog Simulate(const Scenario& sc) {
  const auto wall0 = std::chrono::steady_clock::now();
  const SimulationOptions& o = sc.options;
  const std::string invalid = o.Validate();
  CHECK(invalid.empty()) << "SimulationOptions." << invalid;
  const std::string model_error = ValidateModel(sc.model);
  CHECK(model_error.empty()) << "scenario model: " << model_error;
  const Model& m = sc.model;
  const int nq = m.nq(), nu = m.nu();
  Dynamics dyn(sc);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(dyn.size());
  if (sc.q0.size() > 0) {
    CHECK_EQ(sc.q0.size(), nq) << "q0: expected " << nq << ", got " << sc.q0.size();
    y.head(nq) = sc.q0;
  }
  if (sc.qd0.size() > 0) {
    CHECK_EQ(sc.qd0.size(), nq) << "qd0: expected " << nq << ", got " << sc.qd0.size();
    y.segment(nq, nq) = sc.qd0;
  }
  const int samples = static_cast<int>(std::floor(o.duration / o.sample_period + 1e-9)) + 1;
  SimulationLog log;
  log.t.resize(samples);
  log.q.resize(samples, nq);
  log.q_true.resize(samples, nq);
  log.qd.resize(samples, nq);
  log.u.resize(samples, nu);
  log.tau_ext.resize(samples, nq);
  log.f_ext.resize(samples, 3);
  log.p_ext.resize(samples, 3);
  log.energy.resize(samples);
  log.dissipated.resize(samples);
  log.ext_work.resize(samples);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Integrator45 dopri(&dyn, o);
  std::unique_ptr<CvodeIntegrator> cvode;
  if (o.integrator == Integrator::kCvodeBdf) cvode = std::make_unique<CvodeIntegrator>(&dyn, o, y);
  std::vector<double> breaks = sc.breakpoints;
  std::sort(breaks.begin(), breaks.end());
  size_t next_break = 0;
  double t = 0.0;
  int k = 0;
  for (; k < samples; ++k) {
    const double tk = k * o.sample_period;
    if (k > 0) {
      bool ok = true;
      // Stop at each breakpoint inside (t, tk] and restart the integrator there.
      while (ok && t < tk) {  // t is set to exactly t_stop after each leg
        double t_stop = tk;
        // A breakpoint within round-off of t has been reached; one within round-off of tk
        // is tk (integrating to a stop time 1e-16 away makes CVODE fail, CV_TOO_CLOSE).
        const double eps = 1e-9 * std::max(1.0, std::abs(tk));
        while (next_break < breaks.size() && breaks[next_break] <= t + eps) ++next_break;
        const bool at_break = next_break < breaks.size() && breaks[next_break] <= tk + eps;
        if (at_break && breaks[next_break] < tk - eps) t_stop = breaks[next_break];
        switch (o.integrator) {
          case Integrator::kRk4:
            ok = AdvanceRk4(&dyn, o.rk4_step, &t, t_stop, &y, &log.steps, &log.error);
            break;
          case Integrator::kDormandPrince45:
            ok = dopri.Advance(&t, t_stop, &y, &log.steps, &log.rejected_steps, &log.error);
            if (at_break) dopri.Restart();
            break;
          case Integrator::kCvodeBdf:
            ok = cvode->Advance(&t, t_stop, &y, &log.steps, &log.rejected_steps, &log.error);
            if (ok && at_break) cvode->Restart(t, y);
            break;
        }
        if (ok) t = t_stop;  // the integrators stop within round-off of t_stop
        if (at_break) ++next_break;
      }
      if (!ok || y.head(2 * nq).cwiseAbs().maxCoeff() > 1e6) {
        log.ok = false;
        if (log.error.empty()) log.error = "state diverged at t = " + std::to_string(t);
        break;
      }
    }
    const Eigen::VectorXd q = y.head(nq), qd = y.segment(nq, nq);
    Eigen::VectorXd tau;
    Eigen::Vector3d f, p;
    dyn.CalcLoads(tk, q, qd, &tau, &f, &p);
    log.t[k] = tk;
    log.q_true.row(k) = q.transpose();
    log.q.row(k) = q.transpose();
    if (o.q_noise_std > 0) {
      for (int a = 0; a < nq; ++a) log.q(k, a) += o.q_noise_std * noise(rng);
    }
    log.qd.row(k) = qd.transpose();
    log.u.row(k) = dyn.Input(tk).transpose();
    log.tau_ext.row(k) = tau.transpose();
    log.f_ext.row(k) = f.transpose();
    log.p_ext.row(k) = p.transpose();
    log.energy[k] = CalcKineticEnergy(m, q, qd) + CalcPotentialEnergy(m, q);
    log.dissipated[k] = y[2 * nq];
    log.ext_work[k] = y[2 * nq + 1];
  }
  if (k < samples) {
    // Keep what was simulated; the caller sees ok = false and the reason.
    auto trim = [k](auto& mat) { mat.conservativeResize(k, mat.cols()); };
    log.t.conservativeResize(k);
    trim(log.q);
    trim(log.q_true);
    trim(log.qd);
    trim(log.u);
    trim(log.tau_ext);
    trim(log.f_ext);
    trim(log.p_ext);
    log.energy.conservativeResize(k);
    log.dissipated.conservativeResize(k);
    log.ext_work.conservativeResize(k);
  }
  log.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return log;
}

std::vector<std::string> LogColumns(int nq, int nu) {
  std::vector<std::string> c{"t"};
  auto add = [&](const std::string& prefix, int count) {
    for (int i = 0; i < count; ++i) c.push_back(prefix + std::to_string(i));
  };
  add("q", nq);
  add("u", nu);
  add("tau_ext", nq);
  add("f_ext", 3);
  add("p_ext", 3);
  add("q_true", nq);
  add("qd_true", nq);
  return c;
}

Eigen::MatrixXd LogTable(const SimulationLog& log) {
  const int nq = static_cast<int>(log.q.cols()), nu = static_cast<int>(log.u.cols());
  Eigen::MatrixXd table(log.t.size(), 1 + 4 * nq + nu + 6);
  table << log.t, log.q, log.u, log.tau_ext, log.f_ext, log.p_ext, log.q_true, log.qd;
  return table;
}

}  // namespace softdob
