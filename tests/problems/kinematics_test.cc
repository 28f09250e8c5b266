#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "problems/kinematics.h"
#include "problems/internal/kinematics_impl.h"
#include "problems/pcc_segment.h"
#include "tests/problems/test_models.h"

namespace softdob {
// Proves the kinematics compile for Jets of another size (Sophus' test_so3 idiom).
using Jet6 = ceres::Jet<double, 6>;
template void CalcKinematics<Jet6, double>(const Model&, const VectorX<Jet6>&,
                                           KinematicsTpl<Jet6>*);
template void CalcSegmentPose<Jet6>(const Jet6&, const Jet6&, const Jet6&, const Jet6&,
                                    const Jet6&, bool, SegmentPose<Jet6>*, bool);

namespace {

using testing::MakeTestModel;
using testing::MatricesNear;
using testing::RandomConfiguration;

TEST(PccSegment, TransformIsInSE3ForRandomConfigurations) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uni(-0.5, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    SegmentPose<double> pose;
    const double s = 0.5 + uni(rng);
    CalcSegmentPose(uni(rng), uni(rng), 0.1, 0.1, s, false, &pose);
    EXPECT_TRUE(MatricesNear(pose.R * pose.R.transpose(), Eigen::Matrix3d::Identity(), 1e-14));
    EXPECT_NEAR(pose.R.determinant(), 1.0, 1e-14);
  }
}

TEST(PccSegment, StraightConfigurationValuesAndJetDerivativesAreTheSeriesLimit) {
  const double L = 0.12, d = 0.05;
  for (double eps : {0.0, 1e-12}) {
    using Jet = ceres::Jet<double, 3>;
    SegmentPose<Jet> pose;
    CalcSegmentPose<Jet>(Jet(eps, 0), Jet(-eps, 1), Jet(L, 2), Jet(d), Jet(1.0), true, &pose);
    // First-order expansion R = I + [[0,0,-a],[0,0,-b],[a,b,0]] with a = eps/d, b = -eps/d;
    // the second-order terms are ~ a^2 = 4e-22.
    const double a = eps / d;
    Eigen::Matrix3d expected;
    expected << 1, 0, -a, 0, 1, a, a, -a, 1;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_TRUE(std::isfinite(pose.R(i, j).a));
        EXPECT_NEAR(pose.R(i, j).a, expected(i, j), 1e-20);
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(pose.R(i, j).v[k]));
      }
    }
    // Limits: dR/d(dx) = [[0,0,-1],[0,0,0],[1,0,0]]/d, dt/d(dx) = [-L/(2d), 0, 0].
    EXPECT_NEAR(pose.R(0, 2).v[0], -1.0 / d, 1e-9);
    EXPECT_NEAR(pose.R(2, 0).v[0], 1.0 / d, 1e-9);
    EXPECT_NEAR(pose.R(1, 2).v[1], -1.0 / d, 1e-9);
    EXPECT_NEAR(pose.R(2, 1).v[1], 1.0 / d, 1e-9);
    EXPECT_NEAR(pose.R(0, 0).v[0], 0.0, 1e-9);
    EXPECT_NEAR(pose.t[0].v[0], -L / (2 * d), 1e-9);
    EXPECT_NEAR(pose.t[1].v[1], -L / (2 * d), 1e-9);
    EXPECT_NEAR(pose.t[2].a, L, 1e-15);
    EXPECT_NEAR(pose.t[2].v[2], 1.0, 1e-15);  // dt_z/dL
    // The analytic derivatives carried in SegmentPose agree with the Jets.
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(pose.dt[k][i].a, pose.t[i].v[k], 1e-12);
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(pose.dR[k](i, j).a, pose.R(i, j).v[k], 1e-12);
      }
    }
  }
}

TEST(PccSegment, SeriesAndClosedFormAgreeAcrossTheThreshold) {
  for (double u : {kSeriesThreshold * (1 - 1e-12), kSeriesThreshold * (1 + 1e-12)}) {
    double a, b, da, db;
    CalcBendingFunctions(u, &a, &b, &da, &db);
    const double th = std::sqrt(u);
    EXPECT_NEAR(a, std::sin(th) / th, 1e-15);
    EXPECT_NEAR(b, (1 - std::cos(th)) / u, 1e-15);
    // Derivatives against a central difference with step 1e-6 (error ~ h^2 f''' ~ 1e-13).
    const double h = 1e-6;
    double a1, b1, a0, b0, tmp0, tmp1;
    CalcBendingFunctions(u + h, &a1, &b1, &tmp0, &tmp1);
    CalcBendingFunctions(u - h, &a0, &b0, &tmp0, &tmp1);
    EXPECT_NEAR(da, (a1 - a0) / (2 * h), 1e-9);
    EXPECT_NEAR(db, (b1 - b0) / (2 * h), 1e-9);
  }
}

TEST(PccSegment, AnalyticDerivativesMatchCentralDifferences) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> uni(-0.2, 0.2);
  const double h = 1e-6;  // central difference error ~ h^2 |f'''| ~ 1e-10 here
  for (int trial = 0; trial < 50; ++trial) {
    double c[3] = {uni(rng), uni(rng), 0.1 + 0.1 * uni(rng)};
    const double d = 0.07, s = 0.3 + std::abs(uni(rng)) * 3;
    SegmentPose<double> pose;
    CalcSegmentPose(c[0], c[1], c[2], d, s, true, &pose);
    for (int k = 0; k < 3; ++k) {
      double cp[3] = {c[0], c[1], c[2]}, cm[3] = {c[0], c[1], c[2]};
      cp[k] += h;
      cm[k] -= h;
      SegmentPose<double> p1, p0;
      CalcSegmentPose(cp[0], cp[1], cp[2], d, s, false, &p1);
      CalcSegmentPose(cm[0], cm[1], cm[2], d, s, false, &p0);
      EXPECT_TRUE(MatricesNear(pose.dR[k], (p1.R - p0.R) / (2 * h), 1e-7));
      EXPECT_TRUE(MatricesNear(pose.dt[k], (p1.t - p0.t) / (2 * h), 1e-7));
    }
  }
}

class ChainTest : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(ChainTest, BodyJacobiansMatchCentralDifferences) {
  const auto [n, elongation] = GetParam();
  const Model model = MakeTestModel(n, elongation);
  std::mt19937_64 rng(3 + n);
  const double h = 1e-7;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(model, &rng);
    Kinematics kin;
    CalcKinematics(model, q, &kin);
    for (int seg = 0; seg < n; ++seg) {
      for (double s : {0.0, 0.37, 1.0}) {
        Eigen::Matrix3Xd jv, jw;
        Eigen::Matrix3d R;
        CalcBodyPoint(model, q, kin, seg, s, &jv, &jw, &R);
        Eigen::Matrix3Xd jv_fd(3, model.nq()), jw_fd(3, model.nq());
        for (int a = 0; a < model.nq(); ++a) {
          Eigen::VectorXd qp = q, qm = q;
          qp[a] += h;
          qm[a] -= h;
          Kinematics kp, km;
          CalcKinematics(model, qp, &kp);
          CalcKinematics(model, qm, &km);
          Eigen::Matrix3d Rp, Rm;
          const Eigen::Vector3d pp = CalcBodyPoint(model, qp, kp, seg, s, nullptr, nullptr, &Rp);
          const Eigen::Vector3d pm = CalcBodyPoint(model, qm, km, seg, s, nullptr, nullptr, &Rm);
          jv_fd.col(a) = (pp - pm) / (2 * h);
          jw_fd.col(a) = Axial<double>((Rp - Rm) / (2 * h) * R.transpose());
        }
        // Entries are O(L/d) ~ 1..3; FD truncation ~h^2 * 1e3, rounding ~1e-16/h ~ 1e-9.
        EXPECT_TRUE(MatricesNear(jv, jv_fd, 1e-7)) << "segment " << seg << " s " << s;
        EXPECT_TRUE(MatricesNear(jw, jw_fd, 1e-6)) << "segment " << seg << " s " << s;
      }
    }
  }
}

TEST_P(ChainTest, FramesAreInSE3AndChainComposes) {
  const auto [n, elongation] = GetParam();
  const Model model = MakeTestModel(n, elongation);
  std::mt19937_64 rng(11 + n);
  const Eigen::VectorXd q = RandomConfiguration(model, &rng);
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  for (int i = 0; i <= n; ++i) {
    EXPECT_TRUE(MatricesNear(kin.R[i] * kin.R[i].transpose(), Eigen::Matrix3d::Identity(), 1e-13));
    EXPECT_NEAR(kin.R[i].determinant(), 1.0, 1e-13);
  }
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix3d R;
    const Eigen::Vector3d tip = CalcBodyPoint(model, q, kin, i, 1.0, nullptr, nullptr, &R);
    EXPECT_TRUE(MatricesNear(tip, kin.o[i + 1], 1e-14));
    EXPECT_TRUE(MatricesNear(R, kin.R[i + 1], 1e-14));
    const Eigen::Vector3d base = CalcBodyPoint(model, q, kin, i, 0.0);
    EXPECT_TRUE(MatricesNear(base, kin.o[i], 1e-14));
  }
}

TEST_P(ChainTest, StraightArmAtZeroAndTinyConfigurations) {
  const auto [n, elongation] = GetParam();
  const Model model = MakeTestModel(n, elongation);
  for (double eps : {0.0, 1e-12}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), eps);
    Kinematics kin;
    CalcKinematics(model, q, &kin);
    double z = 0;
    for (int i = 0; i < n; ++i) z += model.segments[i].rest_length + (model.dofs(i) == 3 ? eps : 0);
    EXPECT_NEAR(kin.o[n][2], z, 1e-12);
    EXPECT_TRUE(kin.twist.allFinite());
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, ChainTest,
                         ::testing::Values(std::make_tuple(1, false), std::make_tuple(3, false),
                                           std::make_tuple(3, true), std::make_tuple(5, true)));

}  // namespace
}  // namespace softdob
