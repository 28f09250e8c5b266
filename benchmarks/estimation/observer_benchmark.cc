// Cost of one observer update (eqs. 11 and 12) and of the Cartesian map, for n = 3, 6,
// 12, 30 segments (nq = 2n). Run:
//   estimation_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "estimation/algorithm1.h"
#include "estimation/cartesian_force.h"
#include "estimation/contact_detector.h"
#include "estimation/disturbance_observer.h"
#include "estimation/quasi_static_plant.h"
#include "problems/dynamics.h"

namespace softdob {
namespace {

// The paper's segment (L0 = 0.1 m, d = 0.1 m, 0.1 kg), n times, K = D = 3 I, hanging.
const Model& ChainModel(int n) {
  static std::map<int, Model> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Model m;
  m.name = "chain" + std::to_string(n);
  for (int i = 0; i < n; ++i) m.segments.push_back({0.1, 0.1, 0.1, false});
  m.stiffness = 3.0 * Eigen::MatrixXd::Identity(2 * n, 2 * n);
  m.damping = 3.0 * Eigen::MatrixXd::Identity(2 * n, 2 * n);
  m.gravity = Eigen::Vector3d(0, 0, 9.81);
  ChooseQuadrature(&m);
  return cache.emplace(n, m).first->second;
}

// A smooth posture trajectory (bending ~ 0.5 rad per segment), 100 Hz.
std::vector<Eigen::VectorXd> Trajectory(int nq, int samples) {
  std::vector<Eigen::VectorXd> qs(samples, Eigen::VectorXd(nq));
  for (int k = 0; k < samples; ++k) {
    for (int a = 0; a < nq; ++a) qs[k][a] = 0.04 * std::sin(0.01 * k * (1.0 + 0.1 * a) + a);
  }
  return qs;
}

void BM_Update(benchmark::State& state, bool variable) {
  const int n = static_cast<int>(state.range(0));
  const Model& model = ChainModel(n);
  auto obs = variable ? MakeVariableGainObserver(model, VariableGainParams{})
                      : MakeConstantGainObserver(model, 10.0);
  const std::vector<Eigen::VectorXd> qs = Trajectory(model.nq(), 1024);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(model.nu(), 0.05);
  obs->Reset(0.0, qs[0], u);
  double t = 0.0;
  int k = 0;
  for (auto _ : state) {
    t += 0.01;
    k = (k + 1) & 1023;
    const UpdateStatus s = obs->Update(t, qs[k], u);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(obs->estimate().tau_hat.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["nq"] = model.nq();
}

void BM_UpdateConstantGain(benchmark::State& state) { BM_Update(state, false); }
void BM_UpdateVariableGain(benchmark::State& state) { BM_Update(state, true); }
BENCHMARK(BM_UpdateConstantGain)->Arg(3)->Arg(6)->Arg(12)->Arg(30);

// Issue 19: Algorithm 1 over 10 minutes of arm time (60 holds of 10 s at 100 Hz, 60000
// samples) on the 3-segment chain, GP input u: the trainer's observer, steady-state test,
// appends and the final refit. A bias per hold (tau_ext constant within it) stands in for
// the model error. Arg: GP inducing inputs (0: exact). Target (issue 19): under 10 s.
// Measured (median of 3, this machine): 0.51 s exact, 0.34 s sparse (M = 32), 60 GP samples
// (one per hold, the default max_appends_per_hold).
const QuasiStaticLog& TenMinutesOfHolds(const Model& model) {
  static const QuasiStaticLog log = [&] {
    QuasiStaticOptions o;
    o.duration = 600.0;
    auto hold = [](double t) { return static_cast<int>(t / 10.0); };
    auto u = [&](double t) {
      Eigen::VectorXd v(model.nu());
      for (int a = 0; a < model.nu(); ++a) v[a] = 0.05 * std::sin(1.7 * hold(t) + a);
      return v;
    };
    auto bias = [&](double t) {
      Eigen::VectorXd v(model.nq());
      for (int a = 0; a < model.nq(); ++a) v[a] = 0.01 * std::cos(0.9 * hold(t) + 2 * a);
      return v;
    };
    return SimulateQuasiStatic(model, Eigen::VectorXd::Zero(model.nq()), u, bias, o);
  }();
  return log;
}

void BM_Algorithm1TenMinutes(benchmark::State& state) {
  const Model& model = ChainModel(3);
  const QuasiStaticLog& log = TenMinutesOfHolds(model);
  Algorithm1Options o;
  o.qhat_dot_threshold = 1e-3;
  o.dwell_time = 1.0;
  o.u_tolerance = 1e-9;
  o.inputs.input = GpInput::kU;
  o.inputs.u_scale = 1.0;
  o.gp.num_inducing = static_cast<int>(state.range(0));
  o.gp.fit.restarts = 1;
  int samples = 0;
  for (auto _ : state) {
    Algorithm1Trainer trainer(model, 1.0, o);
    const TrainingResult r = RunAlgorithm1(&trainer, log.t, log.q, log.u);
    trainer.Refit();
    samples = static_cast<int>(r.samples.size());
    benchmark::DoNotOptimize(samples);
  }
  state.counters["gp_samples"] = samples;
  state.counters["log_samples"] = static_cast<double>(log.t.size());
}
BENCHMARK(BM_Algorithm1TenMinutes)->Arg(0)->Arg(32)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UpdateVariableGain)->Arg(3)->Arg(6)->Arg(12)->Arg(30);

void BM_CartesianMap(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Model& model = ChainModel(n);
  CartesianForceMapper mapper(model);
  const std::vector<Eigen::VectorXd> qs = Trajectory(model.nq(), 64);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(model.nq(), 0.1);
  int k = 0;
  for (auto _ : state) {
    k = (k + 1) & 63;
    benchmark::DoNotOptimize(mapper.Map(qs[k], tau, n / 2, 0.5));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CartesianMap)->Arg(3)->Arg(6)->Arg(12)->Arg(30);

// ContactDetector::Update per sample for n segments (nq = 3 n, nu = 4 n: a chamber arm
// that elongates), the threshold test against the change test, on a contact-free stream
// of noise (the change test's onset GLR runs at every 5th sample, the 0.05 s block).
void BM_DetectorUpdate(benchmark::State& state, DetectionMethod method) {
  const int n = static_cast<int>(state.range(0)), nq = 3 * n, nu = 4 * n;
  DetectorOptions o;
  o.method = method;
  o.inputs = method == DetectionMethod::kChange ? nu : 0;
  o.white_noise = Eigen::VectorXd::Constant(nq, 1e-6);
  o.load_model = Eigen::MatrixXd::Constant(nq, 1, 1e-6);
  ContactDetector d(nq, o);
  const Eigen::MatrixXd cov = 1e-4 * Eigen::MatrixXd::Identity(nq, nq), noise = 0.5 * cov;
  std::vector<Eigen::VectorXd> taus = Trajectory(nq, 64);
  for (Eigen::VectorXd& v : taus) v *= 1e-3;  // [N]: noise-sized, no event
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(nq), u = Eigen::VectorXd::Zero(nu);
  double t = 0.0;
  int k = 0;
  for (auto _ : state) {
    k = (k + 1) & 63;
    t += 0.01;
    if (method == DetectionMethod::kChange) {
      benchmark::DoNotOptimize(d.Update(t, q, u, taus[k], cov, noise, 2.0));
    } else {
      benchmark::DoNotOptimize(d.Update(t, q, taus[k], cov, noise, 2.0));
    }
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_DetectorUpdateThreshold(benchmark::State& state) { BM_DetectorUpdate(state, DetectionMethod::kThreshold); }
void BM_DetectorUpdateChange(benchmark::State& state) { BM_DetectorUpdate(state, DetectionMethod::kChange); }
BENCHMARK(BM_DetectorUpdateThreshold)->Arg(3)->Arg(30);
BENCHMARK(BM_DetectorUpdateChange)->Arg(3)->Arg(30);

}  // namespace
}  // namespace softdob

BENCHMARK_MAIN();
