#include <gtest/gtest.h>

#include <random>

#include "problems/dynamics.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"
#include "problems/statics.h"
#include "tests/problems/test_models.h"

namespace softdob {
namespace {

using testing::MatricesNear;

// A hanging 3-segment arm released from a bent configuration.
Scenario FreeSwing(double damping, Integrator integrator) {
  Scenario sc;
  sc.model = testing::MakeTestModel(3, true);
  sc.model.damping = damping * Eigen::MatrixXd::Identity(sc.model.nq(), sc.model.nq());
  sc.q0 = Eigen::VectorXd::Zero(sc.model.nq());
  for (int i = 0; i < 3; ++i) {
    sc.q0[sc.model.offset(i)] = 0.04 * (i + 1);
    sc.q0[sc.model.offset(i) + 1] = -0.02 * i;
  }
  sc.options.duration = 1.0;
  sc.options.integrator = integrator;
  sc.options.rel_tol = 1e-10;
  sc.options.abs_tol = 1e-12;
  sc.options.rk4_step = 1e-4;
  return sc;
}

class IntegratorTest : public ::testing::TestWithParam<Integrator> {};

TEST_P(IntegratorTest, EnergyIsConservedWithoutDamping) {
  const Scenario sc = FreeSwing(0.0, GetParam());
  const SimulationLog log = Simulate(sc);
  ASSERT_TRUE(log.ok) << log.error;
  // The arm swings (kinetic energy reaches a sizeable fraction of the potential drop) ...
  const double range = log.energy.maxCoeff() - log.energy.minCoeff();
  Eigen::VectorXd kinetic(log.t.size());
  for (int k = 0; k < log.t.size(); ++k) {
    kinetic[k] = CalcKineticEnergy(sc.model, log.q_true.row(k).transpose(), log.qd.row(k).transpose());
  }
  EXPECT_GT(kinetic.maxCoeff(), 1e-3);
  // ... while the total stays constant to the integrator's tolerance (rel 1e-10 on the
  // state; energies ~ 0.1 J, so ~1e-8 J allows a few hundred steps of accumulated error).
  EXPECT_LT(range, 1e-7) << IntegratorName(GetParam());
}

TEST_P(IntegratorTest, DampedEnergyLossEqualsDissipatedWork) {
  const Scenario sc = FreeSwing(0.5, GetParam());
  const SimulationLog log = Simulate(sc);
  ASSERT_TRUE(log.ok) << log.error;
  const Eigen::Index last = log.t.size() - 1;
  EXPECT_GT(log.dissipated[last], 1e-3);  // damping did remove energy
  EXPECT_NEAR(log.energy[last] - log.energy[0], -log.dissipated[last], 1e-7);
}

INSTANTIATE_TEST_SUITE_P(All, IntegratorTest,
                         ::testing::Values(Integrator::kRk4, Integrator::kDormandPrince45,
                                           Integrator::kCvodeBdf),
                         [](const auto& info) { return std::string(IntegratorName(info.param)); });

TEST(Simulator, SettlesAtTheIndependentlySolvedStaticEquilibrium) {
  Scenario sc = MakeSimulation1(Simulation1NominalLoad(), 0.0, 20.0);
  const SimulationLog log = Simulate(sc);
  ASSERT_TRUE(log.ok) << log.error;
  const Eigen::VectorXd u = log.u.row(log.t.size() - 1).transpose();
  const Eigen::VectorXd q_end = log.q_true.row(log.t.size() - 1).transpose();
  const StaticSolution sol = SolveStaticEquilibrium(sc.model, u, Simulation1NominalLoad());
  ASSERT_TRUE(sol.converged) << sol.message;
  // The slowest mode decays like exp(-t K/D) ~ exp(-20) ~ 2e-9: the remaining transient is
  // below the 1e-7 checked here (10 s, exp(-10) ~ 5e-5, would not be). 20 s, not 40: the
  // run took 159 s of the sanitizer stage on a loaded machine.
  EXPECT_TRUE(MatricesNear(q_end, sol.q, 1e-7));
}

TEST(Simulator, ExplicitAndImplicitIntegratorsAgree) {
  Scenario sc = MakeSimulation2(Eigen::Vector3d(1, 0, 0), 2.0, 4.0);
  sc.options.integrator = Integrator::kDormandPrince45;
  const SimulationLog a = Simulate(sc);
  sc.options.integrator = Integrator::kCvodeBdf;
  const SimulationLog b = Simulate(sc);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_TRUE(MatricesNear(a.q, b.q, 1e-7));
  // The logged ground truth is Jc^T f for the force at the middle of segment 2.
  const Eigen::Index k = a.t.size() - 1;
  EXPECT_TRUE(MatricesNear(a.f_ext.row(k), Eigen::RowVector3d(1, 0, 0), 0.0));
  EXPECT_GT(a.tau_ext.row(k).norm(), 0.1);
  EXPECT_TRUE(MatricesNear(a.tau_ext.row(k).tail(2), Eigen::RowVector2d::Zero(), 0.0));
}

TEST(Simulator, BreakpointsWithinRoundOffOfASampleTimeAreHandled) {
  // 0.2 + 0.5 != 70 * 0.01 in floating point: the breakpoint lands 1e-16 from a sample.
  const double t_step = 0.2 + 0.5;
  for (Integrator integrator :
       {Integrator::kCvodeBdf, Integrator::kDormandPrince45, Integrator::kRk4}) {
    Scenario sc = MakeSimulation1(Simulation1NominalLoad(), t_step, 1.0);
    sc.breakpoints = {t_step, 0.3 + 1e-13, 1.0};
    sc.options.integrator = integrator;
    const SimulationLog log = Simulate(sc);
    EXPECT_TRUE(log.ok) << IntegratorName(integrator) << ": " << log.error;
    EXPECT_EQ(log.t.size(), 101);
  }
}

TEST(Simulator, RecordsNoiseWithASeedAndKeepsTheTruth) {
  Scenario sc = MakeSimulation1(Simulation1NominalLoad(), 0.5, 1.0);
  sc.options.q_noise_std = 1e-3;
  sc.options.seed = 7;
  const SimulationLog a = Simulate(sc);
  const SimulationLog b = Simulate(sc);
  EXPECT_TRUE(MatricesNear(a.q, b.q, 0.0));  // same seed, same output
  const double std = std::sqrt((a.q - a.q_true).squaredNorm() / a.q.size());
  EXPECT_NEAR(std, 1e-3, 1e-4);  // 606 samples: relative std error ~ 1/sqrt(2 N) ~ 3 %
  sc.options.seed = 8;
  EXPECT_FALSE(MatricesNear(Simulate(sc).q, a.q, 1e-6));
}

TEST(Simulator, DivergenceIsReportedNotHidden) {
  Scenario sc = MakeSimulation1(Simulation1NominalLoad(), 15.0, 2.0);
  sc.options.integrator = Integrator::kRk4;
  sc.options.rk4_step = 5e-3;  // far beyond RK4's stability limit on this stiff problem
  const SimulationLog log = Simulate(sc);
  EXPECT_FALSE(log.ok);
  EXPECT_FALSE(log.error.empty());
  EXPECT_LT(log.t.size(), 201);
}

TEST(Contacts, PenaltyPlanePushesBackAlongItsNormal) {
  Scenario sc = MakeSimulation1(Eigen::VectorXd::Zero(6), 100.0, 8.0);
  sc.tau_ext = nullptr;
  const Eigen::VectorXd u = sc.input(0.0);
  // Where the tip settles without contact.
  const StaticSolution free_sol = SolveStaticEquilibrium(sc.model, u);
  ASSERT_TRUE(free_sol.converged);
  Kinematics kin;
  CalcKinematics(sc.model, free_sol.q, &kin);
  const Eigen::Vector3d tip_free = kin.o[3];
  ASSERT_GT(tip_free.head<2>().norm(), 0.05);
  // A wall halfway between the axis and the free tip, facing the axis.
  const Eigen::Vector3d n = -Eigen::Vector3d(tip_free[0], tip_free[1], 0).normalized();
  const double offset = n.dot(0.5 * tip_free);
  PenaltyContact wall;
  wall.obstacle = MakePlane(n, offset);
  wall.stiffness = 500;
  wall.damping = 5;
  wall.body_radius = 0.01;
  sc.contacts.push_back(wall);
  const SimulationLog log = Simulate(sc);
  ASSERT_TRUE(log.ok) << log.error;
  const Eigen::Index k = log.t.size() - 1;
  const Eigen::Vector3d f = log.f_ext.row(k).transpose();
  // The wall holds the arm back with a force along its normal n (pointing back toward
  // the axis), and the tip stays near the wall instead of reaching its free position.
  ASSERT_GT(f.norm(), 1e-3);
  EXPECT_NEAR(f.normalized().dot(n), 1.0, 1e-12);
  CalcKinematics(sc.model, Eigen::VectorXd(log.q_true.row(k).transpose()), &kin);
  EXPECT_LT(-n.dot(kin.o[3]), -n.dot(tip_free) - 0.01);
  // The logged tau_ext is the generalised force of the contact forces (sum Jc^T f).
  EXPECT_GT(log.tau_ext.row(k).norm(), 1e-3);
}

}  // namespace
}  // namespace softdob

#include "problems/signals.h"

namespace softdob {
namespace {

TEST(Signals, StepsRampsAndSequences) {
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(2, 1.0), b = Eigen::VectorXd::Constant(2, 3.0);
  const Signal step = StepSignal(1.0, a, b);
  EXPECT_EQ(step(0.999)[0], 1.0);
  EXPECT_EQ(step(1.0)[0], 3.0);
  const Signal ramp = RampSignal(1.0, 2.0, a, b);
  EXPECT_EQ(ramp(0.0)[1], 1.0);
  EXPECT_DOUBLE_EQ(ramp(1.25)[1], 1.5);
  EXPECT_EQ(ramp(5.0)[1], 3.0);
  const Signal seq = SequenceSignal({1.0, 2.0, 4.0}, {a, b, a}, 0.5);
  EXPECT_EQ(seq(0.5)[0], 1.0);
  EXPECT_EQ(seq(1.2)[0], 1.0);  // the first hold has no ramp
  EXPECT_DOUBLE_EQ(seq(2.25)[0], 2.0);
  EXPECT_EQ(seq(3.0)[0], 3.0);
  EXPECT_DOUBLE_EQ(seq(4.25)[0], 2.0);
  EXPECT_EQ(seq(9.0)[0], 1.0);
}

}  // namespace
}  // namespace softdob
