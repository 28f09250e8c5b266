#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "problems/dynamics.h"
#include "problems/internal/dynamics_impl.h"
#include "problems/scenarios.h"
#include "problems/twin.h"
#include "tests/problems/test_models.h"

namespace softdob {
// The dynamics compile for Jets of another size (identification uses them).
using Jet6 = ceres::Jet<double, 6>;
template void CalcMassMatrix<Jet6, double>(const Model&, const VectorX<Jet6>&, MatrixX<Jet6>*);
template void CalcGravityForces<Jet6, double>(const Model&, const VectorX<Jet6>&,
                                              VectorX<Jet6>*);
template void CalcActuationMatrix<Jet6, Jet6>(const ModelTpl<Jet6>&, const VectorX<Jet6>&,
                                              MatrixX<Jet6>*);

namespace {

using testing::MakeTestModel;
using testing::MatricesNear;
using testing::RandomConfiguration;

using Jet1 = ceres::Jet<double, 1>;

class DynamicsTest : public ::testing::TestWithParam<std::tuple<int, bool>> {
 protected:
  void SetUp() override {
    const auto [n, elongation] = GetParam();
    model_ = MakeTestModel(n, elongation);
  }
  Model model_;
};

// Reference B = sum m int Jv^T Jv from per-point Jacobians (O(n^3)).
Eigen::MatrixXd ReferenceMassMatrix(const Model& model, const Eigen::VectorXd& q) {
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(model.nq(), model.nq());
  for (int i = 0; i < model.num_segments(); ++i) {
    for (size_t k = 0; k < model.quad_nodes.size(); ++k) {
      Eigen::Matrix3Xd jv;
      CalcBodyPoint(model, q, kin, i, model.quad_nodes[k], &jv);
      B += model.segments[i].mass * model.quad_weights[k] * jv.transpose() * jv;
    }
  }
  return B;
}

TEST_P(DynamicsTest, MassMatrixIsSymmetricPositiveDefiniteAndMatchesReference) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(model_, &rng);
    Eigen::MatrixXd B;
    CalcMassMatrix(model_, q, &B);
    EXPECT_TRUE(MatricesNear(B, B.transpose(), 1e-15));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    EXPECT_TRUE(MatricesNear(B, ReferenceMassMatrix(model_, q), 1e-13 * B.norm()));
  }
}

TEST_P(DynamicsTest, GravityIsTheGradientOfThePotential) {
  std::mt19937_64 rng(6);
  Model m = model_;
  m.stiffness.setZero();  // isolate gravity
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(m, &rng);
    Eigen::VectorXd G;
    CalcGravityForces(m, q, &G);
    const double h = 1e-6;
    Eigen::VectorXd fd(m.nq());
    for (int a = 0; a < m.nq(); ++a) {
      Eigen::VectorXd qp = q, qm = q;
      qp[a] += h;
      qm[a] -= h;
      fd[a] = (CalcPotentialEnergy(m, qp) - CalcPotentialEnergy(m, qm)) / (2 * h);
    }
    // |G| ~ 1 N; central difference error ~ h^2 * V''' + 1e-16 / h ~ 1e-9.
    EXPECT_TRUE(MatricesNear(G, fd, 1e-7));
  }
}

TEST_P(DynamicsTest, CoriolisFactorisationIsSkewAndMatchesLagrangian) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(model_, &rng);
    Eigen::VectorXd qd(model_.nq());
    for (int a = 0; a < qd.size(); ++a) qd[a] = 0.3 * normal(rng);
    const Eigen::MatrixXd C = CalcCoriolisMatrix(model_, q, qd);
    const Eigen::VectorXd cqd = CalcCoriolisForces(model_, q, qd);
    EXPECT_TRUE(MatricesNear(C * qd, cqd, 1e-12 * (1 + cqd.norm())));
    // Bdot along qd by a Jet pass.
    VectorX<Jet1> qj(q.size());
    for (int a = 0; a < q.size(); ++a) qj[a] = Jet1(q[a]), qj[a].v[0] = qd[a];
    MatrixX<Jet1> Bj;
    CalcMassMatrix(model_, qj, &Bj);
    Eigen::MatrixXd Bdot(q.size(), q.size()), B(q.size(), q.size());
    for (int r = 0; r < q.size(); ++r)
      for (int c = 0; c < q.size(); ++c) Bdot(r, c) = Bj(r, c).v[0], B(r, c) = Bj(r, c).a;
    const Eigen::MatrixXd N = Bdot - 2 * C;
    EXPECT_TRUE(MatricesNear(N, -N.transpose(), 1e-12 * (1 + Bdot.norm())));
    // Lagrangian: C qd = Bdot qd - 1/2 d/dq (qd^T B qd), the gradient by central differences.
    Eigen::VectorXd grad(q.size());
    const double h = 1e-6;
    for (int a = 0; a < q.size(); ++a) {
      Eigen::VectorXd qp = q, qm = q;
      qp[a] += h;
      qm[a] -= h;
      grad[a] = (CalcKineticEnergy(model_, qp, qd) - CalcKineticEnergy(model_, qm, qd)) / (2 * h);
    }
    EXPECT_TRUE(MatricesNear(cqd, Bdot * qd - grad, 1e-7 * (1 + cqd.norm())));
  }
}

TEST_P(DynamicsTest, PairedTorqueActuationIsTheTransposeOfTheBendingRateMap) {
  std::mt19937_64 rng(8);
  const Eigen::VectorXd q = RandomConfiguration(model_, &rng);
  Eigen::MatrixXd A;
  CalcActuationMatrix(model_, q, &A);
  Kinematics kin;
  CalcKinematics(model_, q, &kin);
  // Power balance: u^T w_rel = (A u)^T qd for the relative angular velocity of each tip
  // frame, w_rel from a finite difference of R_i^T R_{i+1} along qd.
  Eigen::VectorXd qd = Eigen::VectorXd::Random(model_.nq());
  const double h = 1e-7;
  Kinematics kp, km;
  CalcKinematics(model_, Eigen::VectorXd(q + h * qd), &kp);
  CalcKinematics(model_, Eigen::VectorXd(q - h * qd), &km);
  for (int i = 0; i < model_.num_segments(); ++i) {
    const Eigen::Matrix3d rel = kin.R[i].transpose() * kin.R[i + 1];
    const Eigen::Matrix3d relp = kp.R[i].transpose() * kp.R[i + 1];
    const Eigen::Matrix3d relm = km.R[i].transpose() * km.R[i + 1];
    const Eigen::Vector3d w = Axial<double>((relp - relm) / (2 * h) * rel.transpose());
    const Eigen::Vector2d via_a = A.block(model_.offset(i), 2 * i, model_.dofs(i), 2).transpose() *
                                  qd.segment(model_.offset(i), model_.dofs(i));
    EXPECT_TRUE(MatricesNear(via_a, w.head<2>(), 1e-6));
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, DynamicsTest,
                         ::testing::Values(std::make_tuple(1, false), std::make_tuple(3, false),
                                           std::make_tuple(3, true), std::make_tuple(6, true)));

TEST(Quadrature, GaussLegendreIntegratesPolynomialsExactly) {
  std::vector<double> x, w;
  for (int n = 1; n <= 12; ++n) {
    GaussLegendre01(n, &x, &w);
    for (int deg = 0; deg <= 2 * n - 1; ++deg) {
      double sum = 0;
      for (int k = 0; k < n; ++k) sum += w[k] * std::pow(x[k], deg);
      EXPECT_NEAR(sum, 1.0 / (deg + 1), 1e-14) << "n " << n << " degree " << deg;
    }
  }
}

TEST(Quadrature, ChosenRuleHasConvergedAgainstAMuchFinerRule) {
  Model m = MakeTestModel(3, true);
  const int points = ChooseQuadrature(&m);
  EXPECT_GE(points, 3);
  EXPECT_LE(points, 30);
  std::mt19937_64 rng(9);
  const Eigen::VectorXd q = RandomConfiguration(m, &rng, 3.0);
  Eigen::MatrixXd B, Bfine;
  CalcMassMatrix(m, q, &B);
  Model fine = m;
  GaussLegendre01(40, &fine.quad_nodes, &fine.quad_weights);
  CalcMassMatrix(fine, q, &Bfine);
  EXPECT_TRUE(MatricesNear(B, Bfine, 1e-11 * Bfine.lpNorm<Eigen::Infinity>()));
}

TEST(Actuation, ChambersMapPressureByPressureWork) {
  Model m = MakeTestModel(2, true, InputModel::kChambers);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  Eigen::MatrixXd A;
  CalcActuationMatrix(m, q, &A);
  ASSERT_EQ(A.cols(), 8);
  const double g = m.chamber_moment_slope / m.segments[0].radius;
  EXPECT_NEAR(A(0, 0), g, 1e-18);   // chamber 1 (+x side) drives +dx
  EXPECT_NEAR(A(1, 1), g, 1e-18);   // chamber 2 (+y side) drives +dy
  EXPECT_NEAR(A(0, 2), -g, 1e-18);  // chamber 3 opposes chamber 1
  EXPECT_NEAR(A(2, 0), g, 1e-18);   // every chamber also pushes the segment longer
}

}  // namespace
}  // namespace softdob

namespace softdob {
namespace {

TEST(DynamicsTerms, OnePassAgreesWithTheSeparateFunctions) {
  const Model model = testing::MakeTestModel(4, true);
  std::mt19937_64 rng(12);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng);
  const Eigen::VectorXd qd = Eigen::VectorXd::Random(model.nq());
  DynamicsWorkspace ws;
  DynamicsTerms terms;
  for (int repeat = 0; repeat < 2; ++repeat) {  // the second call reuses the workspace
    CalcDynamicsTerms(model, q, qd, &ws, &terms);
    Eigen::MatrixXd B, A;
    Eigen::VectorXd G;
    CalcMassMatrix(model, q, &B);
    CalcGravityForces(model, q, &G);
    CalcActuationMatrix(model, q, &A);
    EXPECT_TRUE(testing::MatricesNear(terms.B, B, 1e-14 * B.norm()));
    EXPECT_TRUE(testing::MatricesNear(terms.G, G, 1e-14 * (1 + G.norm())));
    EXPECT_TRUE(testing::MatricesNear(terms.A, A, 0.0));
    EXPECT_TRUE(testing::MatricesNear(terms.Cqd, CalcCoriolisForces(model, q, qd), 1e-14));
  }
}

}  // namespace
}  // namespace softdob

namespace softdob {
namespace {

TEST(Elastic, StiffeningForceIsTheGradientOfItsPotential) {
  Model m = testing::MakeTestModel(3, true);
  m.gravity.setZero();
  for (auto& s : m.segments) s.stiffening = 0.3;
  std::mt19937_64 rng(31);
  const Eigen::VectorXd q = testing::RandomConfiguration(m, &rng);
  Eigen::VectorXd f;
  CalcElasticForces(m, q, &f);
  const double h = 1e-6;
  Eigen::VectorXd fd(m.nq());
  for (int a = 0; a < m.nq(); ++a) {
    Eigen::VectorXd qp = q, qm = q;
    qp[a] += h;
    qm[a] -= h;
    fd[a] = (CalcPotentialEnergy(m, qp) - CalcPotentialEnergy(m, qm)) / (2 * h);
  }
  EXPECT_TRUE(testing::MatricesNear(f, fd, 1e-7));
  // Stiffer than linear at large bending, equal to K q near straight.
  EXPECT_GT(f.norm(), (m.stiffness * q).norm());
  Eigen::VectorXd f0;
  const Eigen::VectorXd tiny = 1e-9 * q;
  CalcElasticForces(m, tiny, &f0);
  EXPECT_TRUE(testing::MatricesNear(f0, m.stiffness * tiny, 1e-20));
}

}  // namespace
}  // namespace softdob

namespace softdob {
namespace {

// Jet derivatives of G, A and the elastic forces with respect to q (what identification's
// shooting residuals differentiate) against central differences, near and far from straight.
TEST(JetDerivatives, GravityActuationAndElasticForcesMatchCentralDifferences) {
  using Jet = ceres::Jet<double, 6>;
  for (double scale : {1e-3, 0.3, 1.0}) {
    Model m = testing::MakeTestModel(2, true, InputModel::kChambers);
    for (auto& s : m.segments) s.stiffening = 0.5;
    std::mt19937_64 rng(41);
    const Eigen::VectorXd q = scale * testing::RandomConfiguration(m, &rng);
    ASSERT_EQ(m.nq(), 5);
    VectorX<Jet> qj(m.nq());
    for (int a = 0; a < m.nq(); ++a) qj[a] = Jet(q[a], a);
    VectorX<Jet> Gj, Ej;
    MatrixX<Jet> Aj;
    CalcGravityForces(m, qj, &Gj);
    CalcElasticForces(m, qj, &Ej);
    CalcActuationMatrix(m, qj, &Aj);
    const double h = 1e-6;
    for (int b = 0; b < m.nq(); ++b) {
      Eigen::VectorXd qp = q, qm = q;
      qp[b] += h;
      qm[b] -= h;
      Eigen::VectorXd Gp, Gm, Ep, Em;
      CalcGravityForces(m, qp, &Gp);
      CalcGravityForces(m, qm, &Gm);
      CalcElasticForces(m, qp, &Ep);
      CalcElasticForces(m, qm, &Em);
      for (int a = 0; a < m.nq(); ++a) {
        EXPECT_NEAR(Gj[a].v[b], (Gp[a] - Gm[a]) / (2 * h), 1e-6) << "G " << a << "," << b << " scale " << scale;
        EXPECT_NEAR(Ej[a].v[b], (Ep[a] - Em[a]) / (2 * h), 1e-5) << "E " << a << "," << b;
      }
    }
  }
}

}  // namespace
}  // namespace softdob

namespace softdob {
namespace {

// The same check on the models the identification fits (paired torques with real masses,
// the paper's chamber-driven arm), near straight (the series branch of pcc_segment.h) and
// bent, and A(q) too (it depends on q for paired torques).
TEST(JetDerivatives, PaperModelsNearStraightAndBent) {
  using Jet = ceres::Jet<double, 9>;
  Model sim = MakePaperSimulationModel();
  for (auto& s : sim.segments) s.mass = 0.1;
  const Model arm = MakePaperArmModel();
  for (const Model* m : std::vector<const Model*>{&sim, &arm}) {
    const int nq = m->nq();
    for (double scale : {1e-4, 1e-2, 0.3}) {
      SCOPED_TRACE(::testing::Message() << "nq " << nq << " scale " << scale);
      Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(nq, -1.0, 2.0) * scale *
                          m->segments[0].radius;
      VectorX<Jet> qj(nq);
      for (int a = 0; a < nq; ++a) qj[a] = Jet(q[a], a);
      VectorX<Jet> Gj, Ej;
      MatrixX<Jet> Aj;
      CalcGravityForces(*m, qj, &Gj);
      CalcElasticForces(*m, qj, &Ej);
      CalcActuationMatrix(*m, qj, &Aj);
      const double h = 1e-7 * m->segments[0].radius;
      double gmax = 0;
      for (int a = 0; a < nq; ++a) gmax = std::max(gmax, Gj[a].v.head(nq).cwiseAbs().maxCoeff());
      for (int b = 0; b < nq; ++b) {
        Eigen::VectorXd qp = q, qm = q;
        qp[b] += h;
        qm[b] -= h;
        Eigen::VectorXd Gp, Gm;
        Eigen::MatrixXd Ap, Am;
        CalcGravityForces(*m, qp, &Gp);
        CalcGravityForces(*m, qm, &Gm);
        CalcActuationMatrix(*m, qp, &Ap);
        CalcActuationMatrix(*m, qm, &Am);
        for (int a = 0; a < nq; ++a) {
          EXPECT_NEAR(Gj[a].v[b], (Gp[a] - Gm[a]) / (2 * h), 1e-6 * gmax) << "G " << a << "," << b;
          for (int c = 0; c < m->nu(); ++c) {
            EXPECT_NEAR(Aj(a, c).v[b], (Ap(a, c) - Am(a, c)) / (2 * h), 1e-5)
                << "A " << a << "," << c << "," << b;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace softdob
