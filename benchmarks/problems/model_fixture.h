#ifndef SOFTDOB_BENCHMARKS_PROBLEMS_MODEL_FIXTURE_H_
#define SOFTDOB_BENCHMARKS_PROBLEMS_MODEL_FIXTURE_H_

// Shared fixture (pinocchio's benchmark/model-fixture.hpp idea): an n-segment copy of the
// paper's simulated robot at a bent configuration, n = state.range(0).

#include <benchmark/benchmark.h>

#include <cmath>

#include "problems/dynamics.h"
#include "problems/scenarios.h"

namespace softdob {

class ModelFixture : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State& state) override {
    const int n = static_cast<int>(state.range(0));
    model = MakePaperSimulationModel();
    model.segments.assign(n, model.segments[0]);
    model.stiffness = 3.0 * Eigen::MatrixXd::Identity(2 * n, 2 * n);
    model.damping = model.stiffness;
    ChooseQuadrature(&model);
    q.resize(2 * n);
    qd.resize(2 * n);
    for (int i = 0; i < 2 * n; ++i) {
      q[i] = 0.05 * std::sin(1.3 * i + 0.2);
      qd[i] = 0.1 * std::cos(0.7 * i);
    }
  }
  Model model;
  Eigen::VectorXd q, qd;
};

}  // namespace softdob

#endif  // SOFTDOB_BENCHMARKS_PROBLEMS_MODEL_FIXTURE_H_
