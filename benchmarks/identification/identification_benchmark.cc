// Identification time for 60 s of 100 Hz logs on 3 segments (issue 6): the paper's arm
// (problems/twin.h MakePaperArmModel: 9 coordinates, 12 chambers, damping 340..840 N s/m),
// simulated with the full model (1) under 20 pressure steps held 3 s each, 0.1 mm seeded
// noise on q. Statics (stiffness per segment, fixed actuation) alone and statics + damping
// (multiple shooting on model (2)), from the nominal-by-half initial guess. Run:
//   identification_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "identification/identify.h"
#include "identification/internal/residuals.h"
#include "problems/scenarios.h"
#include "problems/signals.h"
#include "problems/simulator.h"
#include "problems/twin.h"

namespace softdob {
namespace {

const IdentLog& ArmLog() {
  static const IdentLog log = [] {
    const Model arm = MakePaperArmModel();
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> pressure(0.0, 1e5);
    std::vector<double> times;
    std::vector<Eigen::VectorXd> values;
    for (int s = 0; s < 20; ++s) {
      Eigen::VectorXd u(12);
      for (int j = 0; j < 12; ++j) u[j] = pressure(rng);
      times.push_back(3.0 * s);
      values.push_back(u);
    }
    Scenario sc;
    sc.name = "ident_arm_steps";
    sc.model = arm;
    sc.input = SequenceSignal(times, values);
    sc.breakpoints = times;
    sc.options.duration = 60.0;
    sc.options.sample_period = 0.01;
    const SimulationLog sim = Simulate(sc);
    CHECK(sim.ok) << sim.error;
    IdentLog l;
    l.name = "arm60s";
    l.t = sim.t;
    l.q = sim.q_true;
    l.u = sim.u;
    std::normal_distribution<double> noise(0.0, 1e-4);
    for (int i = 0; i < l.q.rows(); ++i) {
      for (int j = 0; j < l.q.cols(); ++j) l.q(i, j) += noise(rng);
    }
    return l;
  }();
  return log;
}

struct ArmRun {
  bool transients = true;
  double window = 3.0;     // transient_window [s]
  int threads = 1;
  double taus = 5.0;       // transient_time_constants
  int substeps = 0;        // 0: chosen (1 here)
};

void BM_IdentifyArm60s(benchmark::State& state, ArmRun run) {
  const bool transients = run.transients;
  const IdentLog& log = ArmLog();
  Model initial = MakePaperArmModel();
  initial.stiffness *= 0.5;
  initial.damping = 250.0 * Eigen::MatrixXd::Identity(9, 9);
  IdentificationOptions o;
  o.stiffness = StiffnessParametrisation::kPerSegment;
  o.rest.q_threshold = 1e-3;
  o.transients = transients;
  o.transient_window = run.window;
  o.num_threads = run.threads;
  o.transient_time_constants = run.taus;
  o.substeps = run.substeps;
  double seconds_damping = 0;
  int iterations_damping = 0;
  double worst_rel = 0;  // damping relative error against the simulated truth
  for (auto _ : state) {
    const IdentificationResult r = Identify(initial, {log}, o);
    benchmark::DoNotOptimize(r.model.stiffness(0, 0));
    if (r.stages.size() > 1) {
      seconds_damping = r.stages[1].seconds;
      iterations_damping = r.stages[1].iterations;
    }
    const Model truth = MakePaperArmModel();
    for (int i = 0; i < 9 && transients; ++i) {
      worst_rel = std::max(worst_rel, std::abs(r.model.damping(i, i) / truth.damping(i, i) - 1));
    }
  }
  state.counters["samples"] = log.samples();
  if (transients) {
    state.counters["damping_stage_s"] = seconds_damping;
    state.counters["damping_max_rel_err"] = worst_rel;
    state.counters["damping_iterations"] = iterations_damping;
  }
}
// One shooting block of the arm (10 samples, 1 RK4 step each): residuals only, and
// residuals with the three Jacobian blocks.
void BM_ShootingBlock(benchmark::State& state, bool jacobians) {
  const IdentLog& log = ArmLog();
  const Model arm = MakePaperArmModel();
  const int len = 10, nq = 9, k0 = 300;
  std::unique_ptr<ceres::CostFunction> f(ShootingResidual::Create(
      arm, log.t.segment(k0, len + 1), log.q.middleRows(k0, len), log.u.middleRows(k0, len),
      1, true, 1e3));
  Eigen::VectorXd s0 = log.q.row(k0).transpose(), s1 = log.q.row(k0 + len).transpose();
  Eigen::VectorXd theta = arm.damping.diagonal().array().log();
  const double* p[] = {s0.data(), theta.data(), s1.data()};
  Eigen::VectorXd r(f->num_residuals());
  Eigen::MatrixXd j0(f->num_residuals(), nq), j1 = j0, j2 = j0;
  double* jac[] = {j0.data(), j1.data(), j2.data()};
  for (auto _ : state) {
    f->Evaluate(p, r.data(), jacobians ? jac : nullptr);
    benchmark::DoNotOptimize(r.data());
  }
}
BENCHMARK_CAPTURE(BM_ShootingBlock, residuals, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ShootingBlock, jacobians, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_IdentifyArm60s, statics, ArmRun{.transients = false})
    ->Unit(benchmark::kMillisecond);
// Statics + damping: the defaults (3 s after each step, cut at 5 time constants of the
// arm, ~1 s; RK4 substeps chosen: 1), on one and two threads; the defaults before
// (8 time constants, 2 substeps); a 1 s window. One iteration each (seconds per run).
void RegisterDamping(const char* name, ArmRun run) {
  benchmark::RegisterBenchmark((std::string("BM_IdentifyArm60s/") + name).c_str(),
                               BM_IdentifyArm60s, run)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
}
const bool registered = [] {
  RegisterDamping("with_damping_default_1thread", {});
  RegisterDamping("with_damping_default_2threads", {.threads = 2});
  RegisterDamping("with_damping_8taus_2substeps_1thread", {.taus = 8.0, .substeps = 2});
  RegisterDamping("with_damping_window1s_1thread", {.window = 1.0});
  return true;
}();

}  // namespace
}  // namespace softdob

BENCHMARK_MAIN();
