// Identification time for 60 s of 100 Hz logs on 3 segments (issue 6): the paper's arm
// (problems/twin.h MakePaperArmModel: 9 coordinates, 12 chambers, damping 340..840 N s/m),
// simulated with the full model (1) under 20 pressure steps held 3 s each, 0.1 mm seeded
// noise on q. Statics (stiffness per segment, fixed actuation) alone and statics + damping
// (multiple shooting on model (2)), from the nominal-by-half initial guess. Run:
//   identification_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>


#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <vector>

#include "benchmarks/identification/cost_ratio.h"
#include "identification/identify.h"
#include "identification/internal/residuals.h"
#include "problems/dynamics.h"
#include "problems/model_io.h"
#include "problems/mujoco_protocol.h"
#include "problems/mujoco_twin.h"
#include "problems/scenarios.h"
#include "problems/signals.h"
#include "problems/simulator.h"
#include "problems/twin.h"

namespace softdob {
namespace {

const IdentLog& ArmLog() {
  static const IdentLog log = cost_ratio::PaperArmStepLog(20);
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
  // Without the kept evaluation (CachingCostFunction), which would make every repeat a copy.
  const auto* shooting = static_cast<const CachingCostFunction*>(f.get());
  for (auto _ : state) {
    shooting->EvaluateWithoutCache(p, r.data(), jacobians ? jac : nullptr);
    benchmark::DoNotOptimize(r.data());
  }
}
// One full-model shooting block (10 samples, 100 steps per sample, residuals and the three
// Jacobian blocks, sensitivity_refresh 10 as identification's default) of the paper's
// simulated robot with real masses (fastest mode ~4e3 1/s: RK4 is stable at 100 steps per
// 10 ms sample), by RK4 and by SDIRK2: the time per step of each, whose ratio sets
// kSdirkCostPerStep (identify.cc).
void BM_FullShootingBlock(benchmark::State& state, ShootingIntegrator integrator) {
  Model m = MakePaperSimulationModel();
  for (auto& s : m.segments) s.mass = 0.1;
  const int nq = m.nq(), len = 10, substeps = 100;
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(len + 1, 0.0, 0.01 * len);
  const Eigen::MatrixXd q = Eigen::MatrixXd::Constant(len, nq, 0.01);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Constant(len, m.nu(), 0.05);
  std::unique_ptr<ceres::CostFunction> f(
      FullShootingResidual::Create(m, t, q, u, substeps, true, 1e3, 10, integrator));
  Eigen::VectorXd s0 = Eigen::VectorXd::Zero(2 * nq), s1 = s0;
  s0.head(nq).setConstant(0.01);
  Eigen::VectorXd theta = m.damping.diagonal().array().log();
  const double* p[] = {s0.data(), theta.data(), s1.data()};
  const int nr = f->num_residuals();
  Eigen::VectorXd r(nr);
  Eigen::MatrixXd j0(nr, 2 * nq), j1(nr, nq), j2(nr, 2 * nq);
  double* jac[] = {j0.data(), j1.data(), j2.data()};
  const auto* shooting = static_cast<const CachingCostFunction*>(f.get());
  for (auto _ : state) {
    CHECK(shooting->EvaluateWithoutCache(p, r.data(), jac));
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["us_per_step"] = benchmark::Counter(
      len * substeps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_FullShootingBlock, rk4, ShootingIntegrator::kRk4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullShootingBlock, sdirk2, ShootingIntegrator::kSdirk2)
    ->Unit(benchmark::kMillisecond);
// The full model's rate x' = f(x) on the paper's arm (data/models/paper_arm.yaml, nq = 9)
// without and with its state Jacobian (CalcFullModelRate, residuals.h), and the Coriolis
// evaluation that the Jacobian differences 4 nq times: what exact sensitivities
// (sensitivity_refresh 0) pay per SDIRK2 stage, the cost behind issue 21's paper-arm ratio.
void BM_FullModelRate(benchmark::State& state, int part) {
  const Model m = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_arm.yaml");
  const int nq = m.nq();
  Eigen::VectorXd x(2 * nq);
  for (int i = 0; i < 2 * nq; ++i) x[i] = 1e-3 * std::sin(1.0 + i);  // bent a little, moving
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(m.nu(), 1e4), d = m.damping.diagonal();
  const Eigen::VectorXd q = x.head(nq), v = x.tail(nq);
  Eigen::VectorXd xdot;
  Eigen::MatrixXd fx;
  for (auto _ : state) {
    if (part == 2) {
      benchmark::DoNotOptimize(CalcCoriolisForces(m, q, v));
    } else {
      CHECK(CalcFullModelRate(m, x, u, d, &xdot, part == 1 ? &fx : nullptr));
      benchmark::DoNotOptimize(xdot.data());
    }
  }
}
BENCHMARK_CAPTURE(BM_FullModelRate, rate, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FullModelRate, rate_and_jacobian, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FullModelRate, one_coriolis, 2)->Unit(benchmark::kMicrosecond);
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
// Issue 21's target, side by side (cost_ratio.h: the cases, and CPU time of the calling
// thread, so that the ratio does not depend on what else runs on a shared machine, unlike
// wall time). Counters: model2_cpu_s, full_cpu_s, cost_ratio = full / model2, and the full
// fit's integrator steps per sample. Arms: the paper's (ArmLog above) and the soft MuJoCo
// arm's training run. softdob_reproduce --only=ident measures the same
// (ident.full_dynamics_cost_ratio.<arm>). Run:
//   SOFTDOB_COST_RATIO=1 identification_benchmark --benchmark_filter=CostRatio
//       --benchmark_repetitions=3
cost_ratio::Case PaperArmCase() { return cost_ratio::PaperArmCase(ArmLog()); }
cost_ratio::Case SoftArmCase() {
  return cost_ratio::SoftArmCase(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/soft_arm.yaml");
}

// refresh >= 0: the full fit with that sensitivity_refresh (identify.h) instead of the
// default (the model (2) fit keeps its own).
void BM_FullDynamicsCostRatio(benchmark::State& state, cost_ratio::Case (*make)(), int refresh) {
  const cost_ratio::Case c = make();
  cost_ratio::Measurement m;
  for (auto _ : state) {
    m = cost_ratio::Measure(c, refresh);
    benchmark::DoNotOptimize(m.model2.model.damping(0, 0) + m.full.model.damping(0, 0));
    for (const auto* r : {&m.model2, &m.full}) {
      for (const StageReport& st : r->stages) {
        std::fprintf(stderr, "%s %s: %d residuals, %d iterations (%d rejected), %.3g s, %s x%d\n",
                     r == &m.model2 ? "model (2)" : "full", st.name.c_str(), st.residuals,
                     st.iterations, st.rejected_steps, st.seconds, st.integrator.c_str(),
                     st.substeps);
      }
      std::fprintf(stderr, "%s damping [N s/m]:", r == &m.model2 ? "model (2)" : "full");
      for (int i = 0; i < r->model.nq(); ++i) std::fprintf(stderr, " %.4g", r->model.damping(i, i));
      std::fprintf(stderr, "\n");
    }
  }
  state.counters["model2_cpu_s"] = m.model2_cpu_s;
  state.counters["full_cpu_s"] = m.full_cpu_s;
  state.counters["cost_ratio"] = m.ratio();
  state.counters["full_substeps"] = m.full.stages.back().substeps;
  state.counters["full_iterations"] = m.full.stages.back().iterations;
  state.counters["model2_iterations"] = m.model2.stages.back().iterations;
  state.counters["full_rms_m"] = m.full.stages.back().rms_after;
  state.counters["full_sdirk2"] = m.full.stages.back().integrator == "sdirk2";
}
// Registered only with SOFTDOB_COST_RATIO=1 in the environment: ~1.5 min per repetition,
// which would triple scripts/benchmark_tables.py's run of this suite.
const bool cost_ratio_registered = [] {
  if (std::getenv("SOFTDOB_COST_RATIO") == nullptr) return false;
  benchmark::RegisterBenchmark("BM_FullDynamicsCostRatio/paper_arm", BM_FullDynamicsCostRatio,
                               PaperArmCase, -1)
      ->Unit(benchmark::kSecond)
      ->Iterations(1);
  benchmark::RegisterBenchmark("BM_FullDynamicsCostRatio/soft_arm", BM_FullDynamicsCostRatio,
                               SoftArmCase, -1)
      ->Unit(benchmark::kSecond)
      ->Iterations(1);
  // The paper's arm against the held Jacobian's refresh (the default is 10): since the
  // SDIRK2 Jacobian is re-assembled at every stage from held parts, every refresh takes the
  // same 5 iterations (the whole held J took 9 to 34); 0: exact sensitivities, 12x the time.
  for (int refresh : {0, 1, 2, 5}) {
    benchmark::RegisterBenchmark(("BM_FullDynamicsCostRatio/paper_arm/refresh:" + std::to_string(refresh)).c_str(),
                                 BM_FullDynamicsCostRatio, PaperArmCase, refresh)
        ->Unit(benchmark::kSecond)
        ->Iterations(1);
  }
  return true;
}();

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
