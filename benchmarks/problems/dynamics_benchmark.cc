// Kinematics and dynamics cost against the number of segments n (issue 2).
//   build/benchmarks/problems/problems_benchmark --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "benchmarks/problems/model_fixture.h"
#include "problems/kinematics.h"

namespace softdob {

BENCHMARK_DEFINE_F(ModelFixture, BM_Kinematics)(benchmark::State& state) {
  Kinematics kin;
  for (auto _ : state) {
    CalcKinematics(model, q, &kin);
    benchmark::DoNotOptimize(kin.twist.data());
  }
}

BENCHMARK_DEFINE_F(ModelFixture, BM_TipJacobian)(benchmark::State& state) {
  Kinematics kin;
  Eigen::Matrix3Xd jv, jw;
  for (auto _ : state) {
    CalcKinematics(model, q, &kin);
    const Eigen::Vector3d p = CalcBodyPoint(model, q, kin, model.num_segments() - 1, 1.0, &jv, &jw);
    benchmark::DoNotOptimize(p.data());
    benchmark::DoNotOptimize(jv.data());
  }
}

BENCHMARK_DEFINE_F(ModelFixture, BM_MassMatrix)(benchmark::State& state) {
  Eigen::MatrixXd B;
  for (auto _ : state) {
    CalcMassMatrix(model, q, &B);
    benchmark::DoNotOptimize(B.data());
  }
}

BENCHMARK_DEFINE_F(ModelFixture, BM_Gravity)(benchmark::State& state) {
  DynamicsWorkspace ws;
  Eigen::VectorXd G;
  for (auto _ : state) {
    CalcGravityForces(model, q, &ws, &G);
    benchmark::DoNotOptimize(G.data());
  }
}

BENCHMARK_DEFINE_F(ModelFixture, BM_Coriolis)(benchmark::State& state) {
  for (auto _ : state) {
    Eigen::VectorXd c = CalcCoriolisForces(model, q, qd);
    benchmark::DoNotOptimize(c.data());
  }
}

// B, C qd, G and A together, as the simulator evaluates them.
BENCHMARK_DEFINE_F(ModelFixture, BM_DynamicsTerms)(benchmark::State& state) {
  DynamicsWorkspace ws;
  DynamicsTerms terms;
  for (auto _ : state) {
    CalcDynamicsTerms(model, q, qd, &ws, &terms);
    benchmark::DoNotOptimize(terms.B.data());
  }
}

// Forward dynamics qdd (adds the Cholesky solve).
BENCHMARK_DEFINE_F(ModelFixture, BM_ForwardDynamics)(benchmark::State& state) {
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(model.nu(), 0.01);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nq());
  for (auto _ : state) {
    Eigen::VectorXd qdd = CalcForwardDynamics(model, q, qd, u, tau);
    benchmark::DoNotOptimize(qdd.data());
  }
}

#define SOFTDOB_SIZES ->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Unit(benchmark::kMicrosecond)
BENCHMARK_REGISTER_F(ModelFixture, BM_Kinematics) SOFTDOB_SIZES;
BENCHMARK_REGISTER_F(ModelFixture, BM_TipJacobian) SOFTDOB_SIZES;
BENCHMARK_REGISTER_F(ModelFixture, BM_MassMatrix) SOFTDOB_SIZES;
BENCHMARK_REGISTER_F(ModelFixture, BM_Gravity) SOFTDOB_SIZES;
BENCHMARK_REGISTER_F(ModelFixture, BM_Coriolis) SOFTDOB_SIZES;
BENCHMARK_REGISTER_F(ModelFixture, BM_DynamicsTerms) SOFTDOB_SIZES;
BENCHMARK_REGISTER_F(ModelFixture, BM_ForwardDynamics) SOFTDOB_SIZES;

}  // namespace softdob

BENCHMARK_MAIN();
