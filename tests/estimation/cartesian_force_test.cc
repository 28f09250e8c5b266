#include <gtest/gtest.h>

#include <random>

#include "estimation/cartesian_force.h"
#include "problems/kinematics.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

// A known force at a known point: tau = Jc^T f, then pinv(Jc^T) tau recovers f with zero
// residual when Jc has full rank 3 (bent robot, point beyond the first segment).
// Tolerance: the SVD is backward stable, error ~ eps cond(Jc) |f|, cond < 1e3 here.
TEST(CartesianForce, RecoversKnownForceAtKnownPoint) {
  const Model model = testing::PaperModel();
  CartesianForceMapper mapper(model);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = 0.1 * uni(rng);  // bending up to ~1.4 rad
    const int segment = 1 + trial % 2;
    const double s = 0.25 + 0.5 * std::abs(uni(rng));
    const Eigen::Vector3d f(uni(rng), uni(rng), uni(rng));
    Kinematics kin;
    CalcKinematics(model, q, &kin);
    Eigen::Matrix3Xd jv;
    const Eigen::Vector3d p = CalcBodyPoint(model, q, kin, segment, s, &jv);
    const Eigen::VectorXd tau = jv.transpose() * f;
    const CartesianForce est = mapper.Map(q, tau, segment, s);
    EXPECT_EQ(est.rank, 3);
    EXPECT_TRUE(testing::MatricesNear(est.force, f, 1e-10));
    EXPECT_TRUE(testing::MatricesNear(est.point, p, 1e-15));
    EXPECT_LT(est.residual_norm, 1e-12);
  }
}

// Straight robot: a point cannot move along the backbone (no elongation), so Jc has rank
// 2 and the axial force is unobservable. The truncated inverse returns the minimum-norm
// force (the lateral part) with zero residual instead of a huge axial component; the
// damped one is close to it.
TEST(CartesianForce, RankDeficientJacobianAtStraightPose) {
  const Model model = testing::PaperModel();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Eigen::Matrix3Xd jv;
  CalcBodyPoint(model, q, kin, 2, 1.0, &jv);
  const Eigen::Vector3d f(0.3, -0.2, 5.0);  // z: along the backbone
  const Eigen::VectorXd tau = jv.transpose() * f;
  CartesianForceMapper truncated(model);
  const CartesianForce a = truncated.Map(q, tau, 2, 1.0);
  EXPECT_EQ(a.rank, 2);
  EXPECT_LT(a.singular_values[2], 1e-12);
  EXPECT_TRUE(testing::MatricesNear(a.force, Eigen::Vector3d(0.3, -0.2, 0.0), 1e-10));
  EXPECT_LT(a.residual_norm, 1e-12);
  CartesianMapOptions o;
  o.method = CartesianMapOptions::Method::kDamped;
  o.damping = 1e-3;
  CartesianForceMapper damped(model, o);
  const CartesianForce b = damped.Map(q, tau, 2, 1.0);
  EXPECT_TRUE(testing::MatricesNear(b.force, a.force, 1e-4));
}

// A load a single tip force cannot explain leaves a residual, and MapTips maps each tip.
TEST(CartesianForce, ResidualAndTips) {
  const Model model = testing::PaperModel();
  Eigen::VectorXd q(6), tau(6);
  q << 0.05, 0.02, -0.04, 0.03, 0.06, -0.01;
  tau << 0.0, 0.0, 0.0, 0.0, 0.3, 0.0;
  CartesianForceMapper mapper(model);
  std::vector<CartesianForce> tips;
  mapper.MapTips(q, tau, &tips);
  ASSERT_EQ(tips.size(), 3u);
  // Segments 1 and 2 tips do not move with q5: those maps cannot explain tau.
  EXPECT_NEAR(tips[0].residual_norm, 0.3, 1e-12);
  EXPECT_NEAR(tips[1].residual_norm, 0.3, 1e-12);
  EXPECT_LT(tips[2].residual_norm, 0.3);
  const CartesianForce single = mapper.Map(q, tau, 2, 1.0);
  EXPECT_EQ(single.force, tips[2].force);
}

}  // namespace
}  // namespace softdob
