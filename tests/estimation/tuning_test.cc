// Issue 7: the gain-schedule family (eqs. (11), (12) and the two extra schedules), the
// gains file, the tuning objective (deterministic, thread-count independent) and the NLopt
// tuner (finds a known optimum, survives NaN / diverging scenarios).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "estimation/gain_schedule.h"
#include "estimation/gains_io.h"
#include "estimation/internal/tuning.h"
#include "problems/errors.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"

namespace softdob {
namespace {

// A short Simulation 1 log (8 s, contact at 4 s) on the paper's model.
SimulationLog ShortLog(double noise = 0.0) {
  Scenario sc = MakeSimulation1(Simulation1NominalLoad(), 4.0, 8.0);
  sc.options.q_noise_std = noise;
  return Simulate(sc);
}

TEST(GainSchedule, PaperGainsReproduceEq12AndConstantReproducesEq11) {
  const Model model = MakePaperSimulationModel();
  const SimulationLog log = ShortLog();
  ASSERT_TRUE(log.ok);
  auto v = MakeVariableGainObserver(model, VariableGainParams{10.0, 10.0, 10.0});
  auto s = MakeScheduleObserver(model, PaperGains());
  const EstimateLog ev = RunObserver(v.get(), log.t, log.q, log.u);
  const EstimateLog es = RunObserver(s.get(), log.t, log.q, log.u);
  EXPECT_LT((ev.tau_hat - es.tau_hat).lpNorm<Eigen::Infinity>(), 1e-12);
  auto c = MakeConstantGainObserver(model, 7.0);
  auto sc = MakeScheduleObserver(model, ConstantGains(7.0));
  const EstimateLog ec = RunObserver(c.get(), log.t, log.q, log.u);
  const EstimateLog esc = RunObserver(sc.get(), log.t, log.q, log.u);
  EXPECT_LT((ec.tau_hat - esc.tau_hat).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(GainSchedule, AutodiffGradientMatchesFiniteDifferences) {
  const Model model = MakePaperSimulationModel();
  GainScheduleParams p = PaperGains();
  p.dynamic_force = true;
  p.force_scale = 0.05;
  p.quiet_input = true;
  p.input_scale = 0.02;
  p.raise = 2.0;
  p.motion_boost = true;
  p.velocity_scale = 0.02;
  p.boost = 3.0;
  const int nq = model.nq(), nu = model.nu(), k = 3 * nq + nu;
  AutoDiffGain<ScheduleGain> gain(ScheduleGain{p, model, nq, nu}, k, nu, "test");
  Eigen::VectorXd eta(k), u(nu);
  for (int i = 0; i < k; ++i) eta[i] = 0.03 * std::sin(1.0 + 0.7 * i);
  for (int i = 0; i < nu; ++i) u[i] = 0.05 * std::cos(0.3 * i);
  Eigen::VectorXd ge(k), gu(nu);
  const double g0 = gain.Gradient(eta.data(), u.data(), ge.data(), gu.data());
  EXPECT_GT(g0, 0.0);
  const double h = 1e-6;
  for (int i = 0; i < k; ++i) {
    Eigen::VectorXd a = eta, b = eta;
    a[i] += h;
    b[i] -= h;
    double d;
    const double fd = (gain.Evaluate(a.data(), u.data(), eta.data(), nullptr, &d) -
                       gain.Evaluate(b.data(), u.data(), eta.data(), nullptr, &d)) /
                      (2 * h);
    EXPECT_NEAR(ge[i], fd, 1e-6 * (1.0 + std::abs(fd))) << "eta " << i;
  }
  for (int i = 0; i < nu; ++i) {
    Eigen::VectorXd a = u, b = u;
    a[i] += h;
    b[i] -= h;
    double d;
    const double fd = (gain.Evaluate(eta.data(), a.data(), eta.data(), nullptr, &d) -
                       gain.Evaluate(eta.data(), b.data(), eta.data(), nullptr, &d)) /
                      (2 * h);
    EXPECT_NEAR(gu[i], fd, 1e-6 * (1.0 + std::abs(fd))) << "u " << i;
  }
}

TEST(GainSchedule, InputLowPassIsExactForLinearInput) {
  // v' = a (u - v) with u linear over the step against a fine RK4 integration.
  const int nq = 1, nu = 2;
  ScheduleFilter f(nq, nu, 5.0, 3.0);
  Eigen::VectorXd q0(1), q1(1), u0(2), u1(2), eta0, eta1;
  q0 << 0.0;
  q1 << 0.0;
  u0 << 1.0, -2.0;
  u1 << 3.0, 0.5;
  f.CalcRestState(q0, Eigen::VectorXd::Zero(2), &eta0);
  const double dt = 0.7;
  f.Advance(dt, eta0, q0, u0, q1, u1, &eta1);
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  const int n = 20000;
  const double h = dt / n;
  auto rhs = [&](double t, const Eigen::Vector2d& x) {
    const Eigen::Vector2d u = u0 + (u1 - u0) * (t / dt);
    return Eigen::Vector2d(3.0 * (u - x));
  };
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    const Eigen::Vector2d k1 = rhs(t, v), k2 = rhs(t + h / 2, v + h / 2 * k1),
                          k3 = rhs(t + h / 2, v + h / 2 * k2), k4 = rhs(t + h, v + h * k3);
    v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(eta1[3], v[0], 1e-10);
  EXPECT_NEAR(eta1[4], v[1], 1e-10);
}

TEST(GainSchedule, ExtraSchedulesTrackTheLogWithoutRejections) {
  const Model model = MakePaperSimulationModel();
  const SimulationLog log = ShortLog(1e-4);
  GainScheduleParams p = PaperGains();
  p.dynamic_force = true;
  p.quiet_input = true;
  p.motion_boost = true;
  auto obs = MakeScheduleObserver(model, p);
  const EstimateLog e = RunObserver(obs.get(), log.t, log.q, log.u);
  EXPECT_EQ(e.rejected, 0);
  ASSERT_TRUE(e.tau_hat.allFinite());
  const Eigen::VectorXd err =
      e.tau_hat.row(e.tau_hat.rows() - 1) - log.tau_ext.row(log.tau_ext.rows() - 1);
  EXPECT_LT(err.lpNorm<Eigen::Infinity>(), 0.02);
}

// The contact-onset schedule: at rest (u long constant, q still) g_move = 1, so the
// steady-state gain equals the schedule without it; while the arm moves under a fresh
// load with u quiet, gamma is raised by up to 1 + b.
TEST(GainSchedule, MotionBoostRaisesGammaAtContactOnsetOnlyAndKeepsTheSteadyStateGain) {
  const Model model = MakePaperSimulationModel();
  // Simulation 1 with the load at 4 s and 20 s to settle (slowest mode ~ K/D = 1 1/s).
  const double contact = 4.0;
  const SimulationLog log = Simulate(MakeSimulation1(Simulation1NominalLoad(), contact, 24.0));
  ASSERT_TRUE(log.ok);
  GainScheduleParams off = PaperGains();
  off.quiet_input = true;
  off.raise = 0.5;
  GainScheduleParams on = off;
  on.motion_boost = true;
  on.velocity_scale = 1e-2;
  on.boost = 4.0;
  auto a = MakeScheduleObserver(model, off);
  auto b = MakeScheduleObserver(model, on);
  const EstimateLog ea = RunObserver(a.get(), log.t, log.q, log.u);
  const EstimateLog eb = RunObserver(b.get(), log.t, log.q, log.u);
  ASSERT_EQ(eb.rejected, 0);
  const Eigen::Index last = log.t.size() - 1;
  // Settled at the end: g_move - 1 ~ b ||eta2||^2 / v_ref^2 is small.
  EXPECT_NEAR(eb.gamma[last] / ea.gamma[last], 1.0, 1e-3);
  double max_ratio = 0.0;
  for (Eigen::Index i = 0; i <= last; ++i) {
    if (log.t[i] > contact) max_ratio = std::max(max_ratio, eb.gamma[i] / ea.gamma[i]);
    EXPECT_LE(eb.gamma[i] / ea.gamma[i], 1.0 + on.boost + 1e-12);
  }
  EXPECT_GT(max_ratio, 1.5);  // the load moves the arm at ~F/D ~ 0.08 m/s >> v_ref
  const Eigen::VectorXd err = eb.tau_hat.row(last) - log.tau_ext.row(last);
  EXPECT_LT(err.lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(GainsIo, RoundTripAndClearErrors) {
  GainScheduleParams p = PaperGains();
  p.gamma0 = 23.456789012345678;
  p.dynamic_force = true;
  p.force_scale = 0.0123;
  p.quiet_input = true;
  p.raise = 3.25;
  p.motion_boost = true;
  p.velocity_scale = 0.0271828182845904;
  p.boost = 4.5;
  const GainScheduleParams r = ParseGains(FormatGains(p), "t.yaml");
  EXPECT_EQ(r.gamma0, p.gamma0);
  EXPECT_TRUE(r.motion_boost);
  EXPECT_EQ(r.velocity_scale, p.velocity_scale);
  EXPECT_EQ(r.boost, p.boost);
  EXPECT_EQ(r.force_scale, p.force_scale);
  EXPECT_EQ(r.raise, p.raise);
  EXPECT_TRUE(r.dynamic_force && r.quiet_input && r.desensitize);
  auto message = [](const std::string& yaml) {
    try {
      ParseGains(yaml, "g.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("pole: 10\n").find("gamma0"), std::string::npos);
  EXPECT_NE(message("gamma0: -1\n").find("gamma0"), std::string::npos);
  EXPECT_NE(message("gamma0: abc\n").find("expected a number"), std::string::npos);
  EXPECT_NE(message("gamma0: 10\ngama: 3\n").find("unknown key"), std::string::npos);
  EXPECT_NE(message("gamma0: 10\ndesensitize: {weight: 3}\n").find("desensitize.enabled"),
            std::string::npos);
  EXPECT_NE(message("gamma0: 10\nquiet_input: {enabled: true, raise: -2}\n").find("g.yaml:2"),
            std::string::npos);
  EXPECT_NE(message("gamma0: [1, 2\n").find("YAML syntax"), std::string::npos);
  // Found by tests/fuzz/fuzz_gains (std::terminate from yaml-cpp): a map used as a key.
  EXPECT_NE(message("!!( {!!gamma0:3}: 10 \xdd\n\nquiet_input: \n").find("a key must be a plain name"),
            std::string::npos);
  EXPECT_NE(message("gamma0: 10\n[a, b]: 3\n").find("a key must be a plain name"),
            std::string::npos);
  EXPECT_NE(message("gamma0: 10\nmotion_boost: {enabled: true, velocity_scale: 0}\n")
                .find("motion_boost.velocity_scale"),
            std::string::npos);
  EXPECT_THROW(ReadGainsFile("/nonexistent/gains.yaml"), InputError);
}

TEST(Scenarios, SpecParsingAndSeededSets) {
  const auto e = ParseScenarioSpec("sim1:2,steps:1");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[1].kind, "steps");
  EXPECT_THROW(ParseScenarioSpec("sim3:2"), InputError);
  EXPECT_THROW(ParseScenarioSpec("sim1:0"), InputError);
  EXPECT_THROW(ParseScenarioSpec("sim1"), InputError);
  EXPECT_THROW(ParseScenarioSpec("sim1:2x"), InputError);
  ScenarioSetOptions o;
  o.entries = e;
  o.seed = 3;
  const auto a = MakeTuningScenarios(MakePaperSimulationModel(), o);
  const auto b = MakeTuningScenarios(MakePaperSimulationModel(), o);
  o.seed = 4;
  const auto c = MakeTuningScenarios(MakePaperSimulationModel(), o);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].tau_ext(20.0), b[0].tau_ext(20.0));
  EXPECT_NE(a[0].tau_ext(20.0), c[0].tau_ext(20.0));
  EXPECT_NE(a[2].input(5.9), a[2].input(0.0));
}

std::vector<TuningCase> SmallCaseSet(uint64_t seed, double noise) {
  ScenarioSetOptions o;
  o.entries = {{"sim1", 2}, {"steps", 1}};
  o.seed = seed;
  o.q_noise_std = noise;
  o.duration = 20.0;
  std::vector<std::string> failures;
  auto cases = SimulateCases(MakeTuningScenarios(MakePaperSimulationModel(), o), 2, &failures);
  EXPECT_TRUE(failures.empty());
  return cases;
}

TEST(Objective, DeterministicAndIndependentOfThreads) {
  const auto cases = SmallCaseSet(5, 1e-4);
  ObjectiveConfig c1;
  c1.threads = 1;
  ObjectiveConfig c2 = c1;
  c2.threads = 3;
  TuningObjective o1(cases, c1, PaperGains()), o2(cases, c2, PaperGains());
  GainScheduleParams p = PaperGains();
  p.gamma0 = 17.0;
  p.dynamic_force = true;
  const ObjectiveValue a = o1.Evaluate(p), b = o1.Evaluate(p), c = o2.Evaluate(p);
  ASSERT_TRUE(std::isfinite(a.value));
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.value, c.value);
  for (size_t i = 0; i < a.cases.size(); ++i) EXPECT_EQ(a.cases[i].cost, c.cases[i].cost);
  // The reference pays no steady-state penalty; its metrics add up.
  const ObjectiveValue& ref = o1.reference();
  double sum = 0.0;
  for (const auto& m : ref.cases) {
    sum += m.transient_error + m.false_alarm_time + m.detection_delay;
    EXPECT_GE(m.detection_delay, 0.0);
  }
  EXPECT_NEAR(ref.value, sum, 1e-9 * sum);
  // The same set re-simulated from its seed gives the same value.
  TuningObjective o3(SmallCaseSet(5, 1e-4), c1, PaperGains());
  EXPECT_EQ(o3.Evaluate(p).value, a.value);
}

TEST(Tuner, FindsAKnownOptimum) {
  // A shifted, badly scaled quadratic plus a Rosenbrock valley: minimum 0 at x*.
  const std::vector<double> xs = {0.3, -0.2, 0.55};
  auto f = [&](const std::vector<double>& x) {
    const double a = x[0] - xs[0], b = x[1] - xs[1], c = x[2] - xs[2];
    return 10 * a * a + b * b + 100 * (c - a) * (c - a) + 0.5 * c * c;
  };
  TunerOptions o;
  o.max_evaluations = 600;
  o.global_fraction = 0.3;
  o.local_xtol = 1e-10;
  int improvements = 0;
  const MinimizeResult r = MinimizeBounded(f, {-1, -1, -1}, {1, 1, 1}, {0.9, 0.9, -0.9}, o,
                                           [&](const std::vector<double>&, double) {
                                             ++improvements;
                                           });
  ASSERT_EQ(r.x.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], xs[i], 1e-4) << i;
  EXPECT_LT(r.value, 1e-7);
  EXPECT_GT(r.initial_value, 1.0);
  EXPECT_LE(r.evaluations, 600);
  EXPECT_GT(improvements, 3);
  for (const std::string g : {"GN_CRS2_LM"}) {
    TunerOptions o2 = o;
    o2.global_algorithm = g;
    o2.local_algorithm = "LN_SBPLX";
    const MinimizeResult r2 = MinimizeBounded(f, {-1, -1, -1}, {1, 1, 1}, {0.9, 0.9, -0.9}, o2);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r2.x[i], xs[i], 1e-3) << g << " " << i;
  }
}

TEST(Tuner, NanAndInfinityScoreInfinityAndTheSearchGoesOn) {
  // NaN on half of the box (the half with the start point), +inf on a stripe.
  auto f = [](const std::vector<double>& x) {
    if (x[0] > 0.5) return std::numeric_limits<double>::quiet_NaN();
    if (std::abs(x[1]) < 0.05) return std::numeric_limits<double>::infinity();
    return (x[0] + 0.4) * (x[0] + 0.4) + (x[1] - 0.3) * (x[1] - 0.3);
  };
  TunerOptions o;
  o.max_evaluations = 300;
  const MinimizeResult r = MinimizeBounded(f, {-1, -1}, {1, 1}, {0.9, 0.0}, o);
  EXPECT_FALSE(std::isfinite(r.initial_value));
  EXPECT_GT(r.infinite_evaluations, 0);
  EXPECT_NEAR(r.x[0], -0.4, 1e-3);
  EXPECT_NEAR(r.x[1], 0.3, 1e-3);
}

TEST(Tuner, TimeAndEvaluationBudgetsStopTheSearch) {
  auto f = [](const std::vector<double>& x) { return std::cos(7 * x[0]) + x[1] * x[1]; };
  TunerOptions o;
  o.max_evaluations = 25;
  MinimizeResult r = MinimizeBounded(f, {-1, -1}, {1, 1}, {0, 0.5}, o);
  EXPECT_LE(r.evaluations, 25);
  o.max_evaluations = 1000000;
  o.max_seconds = 0.2;
  r = MinimizeBounded(f, {-1, -1}, {1, 1}, {0, 0.5}, o);
  EXPECT_LT(r.seconds, 2.0);
  TunerOptions bad;
  bad.global_algorithm = "GN_NOPE";
  EXPECT_THROW(MinimizeBounded(f, {-1, -1}, {1, 1}, {0, 0}, bad), InputError);
}

TEST(Tuner, DivergingScenarioDoesNotAbortTheJob) {
  ScenarioSetOptions o;
  o.entries = {{"sim1", 2}};
  o.seed = 9;
  o.duration = 20.0;
  std::vector<Scenario> scenarios = MakeTuningScenarios(MakePaperSimulationModel(), o);
  // Case 1 diverges in the simulator (RK4 far beyond its stability limit).
  scenarios[1].options.integrator = Integrator::kRk4;
  scenarios[1].options.rk4_step = 5e-3;
  std::vector<std::string> failures;
  std::vector<TuningCase> cases = SimulateCases(scenarios, 2, &failures);
  ASSERT_EQ(cases.size(), 1u);
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_NE(failures[0].find("sim1_1"), std::string::npos);
  // A case whose log diverges (non-finite samples) makes the objective +inf, not a crash.
  TuningCase bad = cases[0];
  bad.name = "bad";
  bad.log.q(bad.log.q.rows() / 2, 0) = std::numeric_limits<double>::quiet_NaN();
  ObjectiveConfig config;
  TuningObjective with_bad({cases[0], bad}, config, PaperGains());
  EXPECT_FALSE(std::isfinite(with_bad.Evaluate(PaperGains()).value));
  EXPECT_EQ(with_bad.Evaluate(PaperGains()).diverged_cases, 1);
  // The tuning job on the surviving case runs to its budget and writes its best point.
  TuningObjective objective(cases, config, PaperGains());
  const std::string out = (std::filesystem::temp_directory_path() / "softdob_tuning_test").string();
  std::filesystem::remove_all(out);
  TunerOptions topt;
  topt.global_algorithm = "GN_DIRECT_L";
  topt.max_evaluations = 12;
  GainScheduleParams base = PaperGains();
  const GainSpace space = DefaultGainSpace(base);
  const TuneResult r = TuneGains(objective, space, base, topt, out);
  // after <= before always holds (the start is evaluated first), so the search must beat
  // a point it is known to visit: DIRECT's first point is the centre of the (log10) box,
  // gamma0 = 10, p = 10, w = sqrt(0.1 * 100) = 3.16 (the start has w = 10), which on this
  // case already scores 12 % below the start (less desensitisation: faster transients).
  // A search that returns its start, or a point it did not evaluate, fails here.
  std::vector<double> centre;
  for (const auto& d : space.dims) centre.push_back(0.5 * (std::log10(d.lower) + std::log10(d.upper)));
  const double centre_value = objective.Evaluate(space.FromVector(centre)).value;
  EXPECT_NEAR(r.before.value, objective.Evaluate(base).value, 1e-12 * r.before.value);
  ASSERT_LT(centre_value, 0.9 * r.before.value);  // the margin the search must find
  EXPECT_LE(r.after.value, centre_value);
  EXPECT_EQ(r.search.value, r.after.value);
  EXPECT_TRUE(std::filesystem::exists(out + "/gains.yaml"));
  EXPECT_TRUE(std::filesystem::exists(out + "/best.json"));
  const GainScheduleParams written = ReadGainsFile(out + "/gains.yaml");
  EXPECT_EQ(objective.Evaluate(written).value, r.after.value);
}

}  // namespace
}  // namespace softdob
