// Cost of one observer update (eqs. 11 and 12) and of the Cartesian map, for n = 3, 6,
// 12, 30 segments (nq = 2n). Run:
//   estimation_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "estimation/cartesian_force.h"
#include "estimation/disturbance_observer.h"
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

}  // namespace
}  // namespace softdob

BENCHMARK_MAIN();
