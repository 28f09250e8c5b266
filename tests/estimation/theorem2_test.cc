// Theorem 2: on the full dynamics (1) (problems/simulator), the observers converge to
// tau_ext once the robot comes to rest (||B qdd + C qd|| -> 0 exponentially).

#include <gtest/gtest.h>

#include "estimation/cartesian_force.h"
#include "estimation/disturbance_observer.h"
#include "estimation/estimate_metrics.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

// Shortened Simulation 1 (load at 6 s, 16 s long): 10 s after the load the transient
// residual is ~e^{-alpha 10}; the simulator's tolerances (rel 1e-8) and the observer's
// O(dt^2 q'') hold error are both below 1e-5 N at rest, so 1e-4 relative is a safe bound.
TEST(Theorem2, BothObserversConvergeOnFullModelSimulation1) {
  const SimulationLog log = Simulate(MakeSimulation1(Simulation1NominalLoad(), 6.0, 16.0));
  ASSERT_TRUE(log.ok) << log.error;
  const Model model = MakePaperSimulationModel();
  for (int variable = 0; variable < 2; ++variable) {
    auto obs = variable ? MakeVariableGainObserver(model, VariableGainParams{})
                        : MakeConstantGainObserver(model, 10.0);
    const EstimateLog est = RunObserver(obs.get(), log.t, log.q, log.u);
    ASSERT_EQ(est.rejected, 0);
    const EstimateErrors e = CalcEstimateErrors(log.t, est.tau_hat, log.tau_ext);
    EXPECT_TRUE(e.has_contact);
    EXPECT_NEAR(e.contact_time, 6.0, 1e-9);
    EXPECT_LT(e.steady_state_error_relative, 1e-4) << (variable ? "eq. 12" : "eq. 11");
    // Cross-talk from dynamic forces exists before contact (the full model is not (2)).
    EXPECT_GT(e.peak_estimate_before_contact, 1e-3);
  }
}

// Simulation 2: a Cartesian force at the middle of segment 2; tau_hat converges to
// Jc^T f and the Cartesian map at that point recovers f (rank 3 at the bent pose).
TEST(Theorem2, CartesianForceRecoveredOnFullModelSimulation2) {
  const Eigen::Vector3d f(1.0, 0.0, 0.0);
  const SimulationLog log = Simulate(MakeSimulation2(f, 6.0, 16.0));
  ASSERT_TRUE(log.ok) << log.error;
  const Model model = MakePaperSimulationModel();
  auto obs = MakeVariableGainObserver(model, VariableGainParams{});
  const EstimateLog est = RunObserver(obs.get(), log.t, log.q, log.u);
  const EstimateErrors e = CalcEstimateErrors(log.t, est.tau_hat, log.tau_ext);
  EXPECT_LT(e.steady_state_error_relative, 1e-4);
  const int last = static_cast<int>(log.t.size()) - 1;
  CartesianForceMapper mapper(model);
  const CartesianForce fe =
      mapper.Map(log.q.row(last).transpose(), est.tau_hat.row(last).transpose(), 1, 0.5);
  EXPECT_EQ(fe.rank, 3);
  EXPECT_TRUE(testing::MatricesNear(fe.force, f, 1e-3));
  EXPECT_TRUE(testing::MatricesNear(fe.point, log.p_ext.row(last).transpose(), 1e-9));
}

}  // namespace
}  // namespace softdob
