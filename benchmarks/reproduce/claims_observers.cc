// Issue 3's claims: the nominal observers (eqs. 11, 12) on the paper's Simulations 1 and 2
// (Sec. III-C, Fig. 4) and Theorem 1's closed form (7).

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "benchmarks/reproduce/claim_util.h"
#include "benchmarks/reproduce/claims.h"
#include "estimation/cartesian_force.h"
#include "estimation/disturbance_observer.h"
#include "estimation/estimate_metrics.h"
#include "estimation/quasi_static_plant.h"
#include "problems/csv_table.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"

namespace softdob::reproduce {
namespace {

constexpr double kContactTime = 15.0;  // [s]
constexpr double kDuration = 30.0;     // [s]

struct ObserverRun {
  EstimateErrors errors;
  int64_t fallback_steps = 0;
};

// Both observers with the paper's parameters (gamma0 = 10, p = 10, w = 10) on one log.
void RunBoth(const Model& model, const SimulationLog& log, ObserverRun* constant,
             ObserverRun* variable, Eigen::MatrixXd* tau_hat_variable = nullptr) {
  auto c = MakeConstantGainObserver(model, 10.0);
  auto v = MakeVariableGainObserver(model, VariableGainParams{10.0, 10.0, 10.0});
  const EstimateLog ec = RunObserver(c.get(), log.t, log.q, log.u);
  const EstimateLog ev = RunObserver(v.get(), log.t, log.q, log.u);
  constant->errors = CalcEstimateErrors(log.t, ec.tau_hat, log.tau_ext);
  constant->fallback_steps = ec.fallback_steps;
  variable->errors = CalcEstimateErrors(log.t, ev.tau_hat, log.tau_ext);
  variable->fallback_steps = ev.fallback_steps;
  if (tau_hat_variable) *tau_hat_variable = ev.tau_hat;
}

struct MonteCarloResult {
  std::vector<double> err_constant, err_variable;
  std::vector<Eigen::VectorXd> loads;
  int failed = 0;
  double cartesian_max_error = 0.0;  // sim2: max |f_hat - f| at the end [N]
};

double Max(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::isnan(x) ? x : std::max(m, x);
  return m;
}

// sim = 1: tau_ext ~ U(-0.3, 0.3) per component; sim = 2: force [a, 0, 0], a ~ U(-1, 1).
MonteCarloResult RunMonteCarlo(const Context& ctx, int sim) {
  const int n = ctx.MonteCarloRuns();
  MonteCarloResult r;
  r.err_constant.assign(n, 0.0);
  r.err_variable.assign(n, 0.0);
  r.loads.assign(n, Eigen::VectorXd());
  std::vector<double> cart(n, 0.0);
  std::vector<int> failed(n, 0);
  const Model model = MakePaperSimulationModel();
  ParallelFor(n, ctx.threads, [&](int i) {
    Scenario sc;
    if (sim == 1) {
      Eigen::VectorXd tau(model.nq());
      for (int a = 0; a < tau.size(); ++a) tau[a] = Uniform(ctx.seed, 1, i * 64 + a, -0.3, 0.3);
      r.loads[i] = tau;
      sc = MakeSimulation1(tau, kContactTime, kDuration);
    } else {
      const double amp = Uniform(ctx.seed, 2, i, -1.0, 1.0);
      r.loads[i] = Eigen::Vector3d(amp, 0.0, 0.0);
      sc = MakeSimulation2(Eigen::Vector3d(amp, 0.0, 0.0), kContactTime, kDuration);
    }
    const SimulationLog log = Simulate(sc);
    if (!log.ok) {
      failed[i] = 1;
      r.err_constant[i] = r.err_variable[i] = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    ObserverRun c, v;
    Eigen::MatrixXd tau_hat;
    RunBoth(model, log, &c, &v, &tau_hat);
    r.err_constant[i] = c.errors.steady_state_error_relative;
    r.err_variable[i] = v.errors.steady_state_error_relative;
    if (sim == 2) {
      CartesianForceMapper mapper(model);
      const int last = static_cast<int>(log.t.size()) - 1;
      const CartesianForce f =
          mapper.Map(log.q.row(last).transpose(), tau_hat.row(last).transpose(), 1, 0.5);
      cart[i] = (f.force - log.f_ext.row(last).transpose()).norm();
    }
  });
  for (int i = 0; i < n; ++i) {
    r.failed += failed[i];
    r.cartesian_max_error = std::max(r.cartesian_max_error, cart[i]);
  }
  return r;
}

void WriteMonteCarloCsv(const Context& ctx, int sim, const MonteCarloResult& r) {
  std::vector<std::string> cols = {"run"};
  const int k = static_cast<int>(r.loads[0].size());
  for (int a = 0; a < k; ++a) cols.push_back((sim == 1 ? "tau_ext" : "f_ext") + std::to_string(a));
  cols.push_back("rel_error_constant");
  cols.push_back("rel_error_variable");
  Eigen::MatrixXd data(r.loads.size(), cols.size());
  for (size_t i = 0; i < r.loads.size(); ++i) {
    data(i, 0) = static_cast<double>(i);
    for (int a = 0; a < k; ++a) data(i, 1 + a) = r.loads[i][a];
    data(i, 1 + k) = r.err_constant[i];
    data(i, 2 + k) = r.err_variable[i];
  }
  WriteCsv((std::filesystem::path(ctx.out) / ("sim" + std::to_string(sim) + "_monte_carlo.csv")).string(),
           cols, data);
}

std::vector<Claim> SimulationClaims(const Context& ctx, int sim) {
  const std::string s = "sim" + std::to_string(sim);
  const Model model = MakePaperSimulationModel();
  const SimulationLog nominal = Simulate(
      sim == 1 ? MakeSimulation1(Simulation1NominalLoad(), kContactTime, kDuration)
               : MakeSimulation2(Eigen::Vector3d(1.0, 0.0, 0.0), kContactTime, kDuration));
  ObserverRun nc, nv;
  if (nominal.ok) RunBoth(model, nominal, &nc, &nv);
  const MonteCarloResult mc = RunMonteCarlo(ctx, sim);
  WriteMonteCarloCsv(ctx, sim, mc);
  const int n = ctx.MonteCarloRuns();
  const std::string load_text =
      sim == 1 ? "tau_ext ~ U(-0.3, 0.3) N per component, a step at 15 s"
               : "force [a, 0, 0] N (S_0) at the middle of segment 2, a ~ U(-1, 1), a step at 15 s";
  const std::string paper_ss =
      sim == 1 ? "Sec. III-C, Simulation 1 repeated 100 times with tau_ext ~ U(-0.3, 0.3): "
                 "'The steady state error was always zero.'"
               : "Sec. III-C, Simulation 2 repeated 100 times with amplitude ~ U(-1, 1) N: "
                 "'Again, the steady state error was always zero.'";
  const std::string paper_ct =
      sim == 1 ? "Fig. 4(b, c): both observers reach the right steady state, but (12) is more "
                 "effective in rejecting the cross-talk from dynamic forces."
               : "Fig. 4(e, f): again, (12) with variable gamma rejects oscillations induced by "
                 "dynamic forces more effectively.";
  std::vector<Claim> claims;
  const char* names[2] = {"constant", "variable"};
  const std::vector<double>* errs[2] = {&mc.err_constant, &mc.err_variable};
  for (int o = 0; o < 2; ++o) {
    Claim c;
    c.id = s + ".max_steady_state_error." + names[o];
    c.paper = paper_ss;
    c.value = Max(*errs[o]);
    c.unit = "1";
    std::ostringstream note;
    note << "Max over " << n << " seeded runs (" << load_text << ") of max_i |tau_hat_i - tau_ext_i|"
         << " at t = 30 s divided by max_i |tau_ext_i|; median " << Fmt(Median(*errs[o]))
         << ". Eq. (" << (o ? "12" : "11") << "), gamma0 = 10" << (o ? ", p = 10, w = 10" : "")
         << ", full model (1) simulated (problems/simulator, 100 Hz log). Zero up to the "
            "simulator's tolerance and the residual transient 15 s after the step, as the paper "
            "says.";
    if (mc.failed) note << " " << mc.failed << " simulations failed (NaN).";
    if (sim == 2) {
      note << " Cartesian map pinv(Jc^T) tau_hat at the true point: max |f_hat - f| = "
           << Fmt(mc.cartesian_max_error) << " N at t = 30 s.";
    }
    c.note = note.str();
    claims.push_back(c);
  }
  const ObserverRun* runs[2] = {&nc, &nv};
  for (int o = 0; o < 2; ++o) {
    Claim c;
    c.id = s + ".crosstalk_peak." + names[o];
    c.paper = paper_ct;
    c.unit = "N";
    if (!nominal.ok) {
      c.value = std::numeric_limits<double>::quiet_NaN();
      c.note = "nominal simulation failed: " + nominal.error;
    } else {
      c.value = runs[o]->errors.peak_estimate_before_contact;
      std::ostringstream note;
      note << "Nominal run (" << (sim == 1 ? "tau_ext = [-0.25, 0.25] N per segment"
                                           : "f = [1, 0, 0] N at the middle of segment 2")
           << "): max ||tau_hat||_inf for t < 15 s (tau_ext = 0 there, so all of it is "
              "cross-talk from B qdd + C qd). ";
      if (o == 1) {
        note << "Ratio to eq. (11): " << Fmt(nv.errors.peak_estimate_before_contact /
                                             nc.errors.peak_estimate_before_contact)
             << " (the paper's qualitative claim holds when < 1). "
             << nv.fallback_steps << " steps used the exact log-ratio gain fallback. ";
      }
      if (sim == 2) note << "Before the contact Simulation 2 is the same run as Simulation 1. ";
      note << "Depends on the unstated radius d = 0.1 m and hanging gravity (problems/scenarios.h).";
      c.note = note.str();
    }
    claims.push_back(c);
  }
  return claims;
}

std::vector<Claim> Theorem1Claims(const Context& ctx) {
  (void)ctx;
  const Model model = MakePaperSimulationModel();
  Eigen::VectorXd u(6);
  u << 0.05, -0.05, 0.05, -0.05, 0.05, -0.05;
  const Eigen::VectorXd tau = Simulation1NominalLoad();
  auto max_error = [&](double dt, bool variable) {
    QuasiStaticOptions o;
    o.duration = kDuration;
    o.sample_period = dt;
    o.step = std::min(1e-3, dt);
    const QuasiStaticLog plant = SimulateQuasiStatic(
        model, Eigen::VectorXd::Zero(6), [&](double) { return u; },
        [&](double t) {
          return t >= kContactTime - 1e-12 ? tau : Eigen::VectorXd::Zero(6).eval();
        },
        o);
    auto obs = variable ? MakeVariableGainObserver(model, VariableGainParams{})
                        : MakeConstantGainObserver(model, 10.0);
    const EstimateLog est = RunObserver(obs.get(), plant.t, plant.q, plant.u);
    // Eq. (7) piecewise (restart at the load step), int gamma by the trapezoid.
    Eigen::VectorXd start = est.tau_hat.row(0).transpose(), load = plant.tau_ext.row(0).transpose();
    double integral = 0.0, err = 0.0;
    for (int k = 1; k < est.t.size(); ++k) {
      integral += 0.5 * (est.gamma[k] + est.gamma[k - 1]) * (est.t[k] - est.t[k - 1]);
      const double a = std::exp(-integral);
      err = std::max(err, (est.tau_hat.row(k).transpose() - (a * start + (1 - a) * load))
                              .cwiseAbs()
                              .maxCoeff());
      if ((plant.tau_ext.row(k).transpose() - load).cwiseAbs().maxCoeff() > 0) {
        start = est.tau_hat.row(k).transpose();
        load = plant.tau_ext.row(k).transpose();
        integral = 0.0;
      }
    }
    return err;
  };
  const double e100 = max_error(0.01, false);
  const double e1000 = max_error(0.001, false);
  const double v100 = max_error(0.01, true);
  Claim c;
  c.id = "theorem1.closed_form_max_error";
  c.paper = "Theorem 1: fed with q from the quasi-static model (2), the observer gives "
            "tau_hat' = gamma (tau_ext - tau_hat), closed form eq. (7).";
  c.value = e100;
  c.unit = "N";
  c.note = "Eq. (11), gamma0 = 10, on model (2) (RK4, 1 ms) with the Simulation 1 input and "
           "load (0.25 N, step at 15 s), sampled at 100 Hz: max over t and components of "
           "|tau_hat - eq. (7)|. The observer is exact for q linear between samples; this is "
           "the first-order-hold error of the smooth q(t), O(dt^2): " + Fmt(e1000) +
           " N at 1 kHz. Eq. (12) with the correction derived from (3): " + Fmt(v100) +
           " N at 100 Hz.";
  return {c};
}

std::vector<Claim> ObserverClaims(const Context& ctx) {
  std::vector<Claim> claims = SimulationClaims(ctx, 1);
  for (Claim& c : SimulationClaims(ctx, 2)) claims.push_back(c);
  for (Claim& c : Theorem1Claims(ctx)) claims.push_back(c);
  return claims;
}

}  // namespace

SOFTDOB_REGISTER_CLAIMS(observers, ObserverClaims);

}  // namespace softdob::reproduce
