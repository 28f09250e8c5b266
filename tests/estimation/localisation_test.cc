#include <gtest/gtest.h>

#include <random>

#include "estimation/localisation.h"
#include "estimation/contact_detector.h"
#include "problems/kinematics.h"
#include "problems/twin.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

// A bent posture of the paper's arm (nominal model, 3 segments x (dx, dy, dL)).
Eigen::VectorXd BentArmPose() {
  Eigen::VectorXd q(9);
  q << 0.004, -0.006, 0.001, 0.007, 0.003, -0.0005, -0.005, 0.008, 0.0008;  // [m]
  return q;
}

Eigen::VectorXd TauOfForce(const Model& model, const Eigen::VectorXd& q, int segment, double s,
                           const Eigen::Vector3d& f, Eigen::Vector3d* point = nullptr) {
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Eigen::Matrix3Xd jv;
  const Eigen::Vector3d p = CalcBodyPoint(model, q, kin, segment, s, &jv);
  if (point) *point = p;
  return jv.transpose() * f;
}

// A known single force at a known point on segments 2 and 3 of the nominal arm model:
// tau = Jc^T f exactly, 9 equations for (s, f), 4 unknowns. The localiser returns the
// point and the force; tolerances: Ceres stops at parameter_tolerance 1e-12 relative and
// the cost is zero at the solution, so s and f come back to ~1e-8 (checked at 1e-6).
TEST(Localisation, KnownForceAtKnownPointIsLocalisedExactly) {
  const Model model = MakePaperArmModel();
  const Eigen::VectorXd q = BentArmPose();
  ContactLocaliser loc(model);
  // Covariance (0.01 N)^2 I: chi2 is the residual in units of 0.01 N.
  const Eigen::MatrixXd cov = 1e-4 * Eigen::MatrixXd::Identity(9, 9);
  const struct {
    int segment;
    double s;
    Eigen::Vector3d f;
  } cases[] = {{1, 0.5, {0.7, 0.7, 0.0}},  {1, 0.3, {-0.4, 0.9, 0.2}},
               {2, 0.5, {0.7, -0.7, 0.0}}, {2, 0.85, {0.2, 0.3, -0.5}},
               {2, 1.0, {1.0, 0.0, 0.3}}};
  for (const auto& c : cases) {
    SCOPED_TRACE("segment " + std::to_string(c.segment + 1) + ", s " + std::to_string(c.s));
    Eigen::Vector3d p;
    const Eigen::VectorXd tau = TauOfForce(model, q, c.segment, c.s, c.f, &p);
    const Localisation r = loc.Localise(q, tau, cov);
    EXPECT_EQ(r.best.segment, c.segment);
    EXPECT_NEAR(r.best.s, c.s, 1e-6);
    EXPECT_TRUE(testing::MatricesNear(r.best.force, c.f, 1e-6));
    EXPECT_TRUE(testing::MatricesNear(r.best.point, p, 1e-8));
    EXPECT_LT(r.best.residual_norm, 1e-8);
    EXPECT_FALSE(r.ambiguous) << "runner-up segment " << r.runner_up.segment + 1 << " s "
                              << r.runner_up.s << " chi2 " << r.runner_up.chi2;
    EXPECT_EQ(r.solver_failures, 0);
  }
}

// A force on segment 1 of the arm: 3 equations (dx1, dy1, dL1) for 4 unknowns, so every
// fraction s explains tau exactly. The segment is still identified (segments 2, 3 carry
// no torque), and the result is flagged ambiguous rather than reporting an arbitrary s.
TEST(Localisation, FirstSegmentOfArmIsAmbiguousAlongItButRightSegment) {
  const Model model = MakePaperArmModel();
  const Eigen::VectorXd q = BentArmPose();
  ContactLocaliser loc(model);
  const Eigen::VectorXd tau = TauOfForce(model, q, 0, 0.5, Eigen::Vector3d(0.7, 0.7, 0.0));
  const Localisation r = loc.Localise(q, tau, 1e-4 * Eigen::MatrixXd::Identity(9, 9));
  EXPECT_EQ(r.best.segment, 0);
  EXPECT_LT(r.best.chi2, 1e-10);
  EXPECT_TRUE(r.ambiguous);
  // Another point on segment 1 (or its tip, the base of segment 2) explains tau as well.
  EXPECT_LE(r.runner_up.arc(), 1.0 + 1e-9);
  EXPECT_LT(r.runner_up.chi2, 1e-10);
}

// The weighted fit: with a non-diagonal covariance the exact solution is unchanged (zero
// residual), and on the paper's simulation robot (2 coordinates per segment) a force on
// segment 3 (6 equations, 4 unknowns) is localised exactly too.
TEST(Localisation, WeightedAndSimulationRobot) {
  const Model model = testing::PaperModel();
  Eigen::VectorXd q(6);
  q << 0.03, -0.02, 0.05, 0.01, -0.04, 0.03;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd a(6, 6);
  for (int i = 0; i < 36; ++i) a(i) = n01(rng);
  // Small (sd ~ 3 mN) so that another point cannot explain tau within the noise.
  const Eigen::MatrixXd cov = 1e-6 * (a * a.transpose() + 6.0 * Eigen::MatrixXd::Identity(6, 6));
  const Eigen::Vector3d f(0.5, -0.2, 0.8);
  const Eigen::VectorXd tau = TauOfForce(model, q, 2, 0.4, f);
  ContactLocaliser loc(model);
  const Localisation r = loc.Localise(q, tau, cov);
  EXPECT_EQ(r.best.segment, 2);
  EXPECT_NEAR(r.best.s, 0.4, 1e-6);
  EXPECT_TRUE(testing::MatricesNear(r.best.force, f, 1e-6));
  EXPECT_FALSE(r.ambiguous) << "runner-up segment " << r.runner_up.segment + 1 << " s "
                            << r.runner_up.s << " chi2 " << r.runner_up.chi2;
}

// Noise: tau perturbed by N(0, Sigma) still picks the right segment with chi2 of the
// order of the degrees of freedom left (9 - 4 = 5), and the estimated point stays near.
TEST(Localisation, NoisyTauKeepsSegment) {
  const Model model = MakePaperArmModel();
  const Eigen::VectorXd q = BentArmPose();
  ContactLocaliser loc(model);
  const double sigma = 0.01;  // [N]
  const Eigen::MatrixXd cov = sigma * sigma * Eigen::MatrixXd::Identity(9, 9);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  int right = 0;
  double chi2_sum = 0;
  const int trials = 10;
  for (int k = 0; k < trials; ++k) {
    Eigen::VectorXd tau = TauOfForce(model, q, 2, 0.5, Eigen::Vector3d(1.0, -1.0, 0.0));
    for (int i = 0; i < 9; ++i) tau[i] += sigma * n01(rng);
    const Localisation r = loc.Localise(q, tau, cov);
    right += r.best.segment == 2;
    chi2_sum += r.best.chi2;
    EXPECT_NEAR(r.best.s, 0.5, 0.1);
  }
  EXPECT_EQ(right, trials);
  // The mean of 10 chi2(5) values is chi2(50) / 10: inside [2.47, 8.96] with probability
  // 0.999 (its 0.05 % and 99.95 % quantiles); checked with a margin.
  EXPECT_GT(chi2_sum / trials, 2.0);
  EXPECT_LT(chi2_sum / trials, 9.5);
}


// Near a junction the proximal preference's threshold is scaled by junction_chi2_scale: a
// force at s = 0.1 on segment 2 of the arm, sized so that segment 1 (which fits its own 3
// coordinates exactly at any s) misses by chi2 = 15 (above chi2_0.95(3) = 7.81, below
// 3 x 7.81): the plain test keeps segment 2, the scaled one takes segment 1. The same margin
// at s = 0.5 (not near the junction) keeps segment 2 with either scale.
TEST(Localisation, JunctionScaleActsOnlyNearTheJunction) {
  const Model model = MakePaperArmModel();
  const Eigen::VectorXd q = BentArmPose();
  const Eigen::MatrixXd cov = 1e-4 * Eigen::MatrixXd::Identity(9, 9);
  LocalisationOptions scaled;
  scaled.junction_chi2_scale = 3.0;
  const ContactLocaliser plain_loc(model), scaled_loc(model, scaled);
  for (double s : {0.1, 0.5}) {
    SCOPED_TRACE("s " + std::to_string(s));
    const Eigen::Vector3d dir(0.6, -0.8, 0.0);
    // Segment 1 explains coordinates 0..2 exactly: its chi2 is that of coordinates 3..8.
    const double chi2_unit = TauOfForce(model, q, 1, s, dir).tail(6).squaredNorm() / 1e-4;
    const Eigen::VectorXd tau = TauOfForce(model, q, 1, s, std::sqrt(15.0 / chi2_unit) * dir);
    const Localisation p = plain_loc.Localise(q, tau, cov);
    const Localisation k = scaled_loc.Localise(q, tau, cov);
    EXPECT_EQ(p.best.segment, 1);
    EXPECT_NEAR(p.best.s, s, 1e-5);
    EXPECT_EQ(k.best.segment, s < 0.25 ? 0 : 1);
  }
}

// The overdispersion at known points: exact tau gives chi2 ~ 0 (scale 1); tau with noise
// of c = 4 times the covariance passed gives a mean chi2 of ~4 x (9 - 3) (40 contacts: the
// mean of 40 chi2(6) has a relative sd of sqrt(2 / 240) = 0.09; checked at 0.3).
TEST(Localisation, ChiSquareScaleAtKnownPoints) {
  const Model model = MakePaperArmModel();
  const Eigen::VectorXd q = BentArmPose();
  const double sigma = 0.01;
  const Eigen::MatrixXd cov = sigma * sigma * Eigen::MatrixXd::Identity(9, 9);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  std::vector<KnownContact> exact, noisy;
  for (int k = 0; k < 40; ++k) {
    const int seg = k % 3;
    const Eigen::Vector3d f(n01(rng), n01(rng), 0.3 * n01(rng));
    const Eigen::VectorXd tau = TauOfForce(model, q, seg, 0.5, f);
    exact.push_back({q, tau, cov, seg, 0.5});
    Eigen::VectorXd t = tau;
    for (int i = 0; i < 9; ++i) t[i] += 2.0 * sigma * n01(rng);
    noisy.push_back({q, t, cov, seg, 0.5});
  }
  const ContactChi2Calibration e = CalibrateContactChi2Scale(model, exact);
  EXPECT_EQ(e.dof, 6);
  EXPECT_LT(e.mean_chi2, 1e-12);
  EXPECT_EQ(e.scale, 1.0);
  const ContactChi2Calibration n = CalibrateContactChi2Scale(model, noisy);
  EXPECT_EQ(n.contacts, 40);
  EXPECT_NEAR(n.scale, 4.0, 0.3 * 4.0);
  EXPECT_EQ(CalibrateContactChi2Scale(model, {}).scale, 1.0);
}

// A noise covariance N (diagonal, sd 2-4 mN) and a predicted covariance S = N + M whose
// model-error part M (correlated, sd ~30 mN) dominates, as on a real arm.
void NoiseAndPredicted(Eigen::MatrixXd* noise, Eigen::MatrixXd* predicted) {
  const int n = 9;
  noise->setZero(n, n);
  for (int i = 0; i < n; ++i) (*noise)(i, i) = std::pow(2e-3 * (1.0 + 0.25 * i), 2);
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n * n; ++i) a(i) = n01(rng);
  *predicted = *noise + 9e-4 * (a * a.transpose() / n + Eigen::MatrixXd::Identity(n, n));
}

// Score under the covariance Localise used gives back Localise's own chi2 and ambiguity
// (the same operations: bit for bit), and the degrees of freedom nq - 4 on segment 3, nq - 3
// on segment 1 (3 coordinates: every s fits them, so s is not a fitted parameter there).
TEST(LocalisationScore, UnderTheLocalisersCovarianceIsItsOwnStatistic) {
  const Model model = MakePaperArmModel();
  const Eigen::VectorXd q = BentArmPose();
  Eigen::MatrixXd noise, predicted;
  NoiseAndPredicted(&noise, &predicted);
  const ContactLocaliser loc(model);
  std::mt19937_64 rng(23);
  std::normal_distribution<double> n01;
  const Eigen::MatrixXd l = noise.llt().matrixL();
  for (int seg : {0, 2}) {
    SCOPED_TRACE("segment " + std::to_string(seg + 1));
    Eigen::VectorXd z(9);
    for (int i = 0; i < 9; ++i) z[i] = n01(rng);
    // tau from N(Jc^T f, N): the right segment under either covariance.
    const Eigen::VectorXd tau = TauOfForce(model, q, seg, 0.5, Eigen::Vector3d(1, -1, 0)) + l * z;
    for (const Eigen::MatrixXd* cov : {&noise, &predicted}) {
      const Localisation r = loc.Localise(q, tau, *cov);
      ASSERT_EQ(r.best.segment, seg);
      const LocalisationScore sc = loc.Score(q, tau, r, *cov);
      EXPECT_EQ(sc.chi2, r.best.chi2);
      EXPECT_EQ(sc.ambiguous, r.ambiguous);
      EXPECT_EQ(sc.runner_up_chi2, r.runner_up.chi2);
      EXPECT_EQ(sc.runner_up_segment, r.runner_up.segment);
      EXPECT_EQ(sc.dof, seg == 0 ? 6 : 5);
      EXPECT_NEAR(sc.p_value, ChiSquareSurvival(r.best.chi2, sc.dof), 1e-15);
    }
  }
}

// The noise-weighted solution's statistic under the predicted covariance, on a contact at
// a known point (segment 3, s = 0.5, 1.4 N) with tau drawn from N(Jc^T f, S), S = N + M:
// over 400 seeded draws its mean is near dof = 9 - 4 = 5, while the noise-weighted chi2
// (the localiser's own) is ~100 times larger. Not exactly 5: the noise-weighted fit is not
// S's least-squares fit, so r^T S^-1 r = e^T B e, B = (I - P)^T S^-1 (I - P), P the
// noise-weighted projection onto the fitted directions d(Jc^T f)/d(s, f) (linearised at the
// true point), has mean tr(B S) >= 5 (6.06 here: the weighting mismatch adds 1.06) and
// variance 2 tr((B S)^2). Tolerances: the mean of the draws within 4 standard errors
// (sqrt(2 tr((B S)^2) / 400) = 0.19) of tr(B S); tr(B S) - 5 below 0.25 dof; the noise chi2's
// mean above 20 x the predicted one's (the ratio is ~S / N ~ 100).
TEST(LocalisationScore, PredictedChi2HasTheChiSquareMeanWhereTheNoiseOnesDoesNot) {
  const Model model = MakePaperArmModel();
  const Eigen::VectorXd q = BentArmPose();
  Eigen::MatrixXd noise, predicted;
  NoiseAndPredicted(&noise, &predicted);
  const ContactLocaliser loc(model);
  const Eigen::Vector3d f(1.0, -1.0, 0.0);
  const Eigen::VectorXd tau0 = TauOfForce(model, q, 2, 0.5, f);
  // The linearised expectation: columns d(Jc^T f)/ds (central difference) and Jc^T.
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Eigen::Matrix3Xd jp, jm, jv;
  CalcBodyPoint(model, q, kin, 2, 0.5 + 1e-6, &jp);
  CalcBodyPoint(model, q, kin, 2, 0.5 - 1e-6, &jm);
  CalcBodyPoint(model, q, kin, 2, 0.5, &jv);
  Eigen::MatrixXd a(9, 4);
  a.col(0) = (jp - jm).transpose() * f / 2e-6;
  a.rightCols(3) = jv.transpose();
  const Eigen::MatrixXd w = noise.inverse();
  const Eigen::MatrixXd p = a * (a.transpose() * w * a).inverse() * a.transpose() * w;
  const Eigen::MatrixXd i_p = Eigen::MatrixXd::Identity(9, 9) - p;
  const Eigen::MatrixXd bs = i_p.transpose() * predicted.inverse() * i_p * predicted;
  const double expected = bs.trace(), variance = 2.0 * (bs * bs).trace();
  const int kDraws = 400;
  std::mt19937_64 rng(29);
  std::normal_distribution<double> n01;
  const Eigen::MatrixXd l = predicted.llt().matrixL();
  double sum_pred = 0.0, sum_noise = 0.0;
  int dof = -1, right = 0;
  for (int k = 0; k < kDraws; ++k) {
    Eigen::VectorXd z(9);
    for (int i = 0; i < 9; ++i) z[i] = n01(rng);
    const Eigen::VectorXd tau = tau0 + l * z;
    const Localisation r = loc.Localise(q, tau, noise);
    const LocalisationScore sc = loc.Score(q, tau, r, predicted);
    right += r.best.segment == 2;
    sum_pred += sc.chi2;
    sum_noise += r.best.chi2;
    if (r.best.segment == 2) dof = sc.dof;
  }
  const double mean_pred = sum_pred / kDraws, mean_noise = sum_noise / kDraws;
  const double se = std::sqrt(variance / kDraws);
  std::printf("expected %.3f (sd of the mean %.3f), mean chi2_predicted %.3f, mean noise chi2 "
              "%.1f, right segment %d of %d\n", expected, se, mean_pred, mean_noise, right, kDraws);
  EXPECT_EQ(dof, 5);
  EXPECT_EQ(right, kDraws);
  EXPECT_GE(expected, 5.0 - 1e-9);
  EXPECT_LT(expected - 5.0, 0.25 * 5);
  EXPECT_NEAR(mean_pred, expected, 4.0 * se);
  EXPECT_GT(mean_noise, 20.0 * mean_pred);
}

// The ambiguity on the predicted scale: a force on segment 1 (every s explains its 3
// coordinates) is ambiguous on both scales; a force on segment 3 sized so that the nearest
// other point (>= min_separation away) misses by chi2 0.5 under S (re-scored) misses by ~50x
// more under N: ambiguous_predicted fires, the noise-scale ambiguity does not; 10x that
// force (chi2 x 100, 50 under S): neither. chi2 is homogeneous of degree 2 in tau (f scales
// with tau, s does not move), so the sizes follow from one localisation of a unit force.
TEST(LocalisationScore, AmbiguityOnThePredictedScale) {
  const Model model = MakePaperArmModel();
  const Eigen::VectorXd q = BentArmPose();
  Eigen::MatrixXd noise, predicted;
  NoiseAndPredicted(&noise, &predicted);
  const ContactLocaliser loc(model);
  {
    const Eigen::VectorXd tau = TauOfForce(model, q, 0, 0.5, Eigen::Vector3d(0.7, 0.7, 0.0));
    const Localisation r = loc.Localise(q, tau, noise);
    const LocalisationScore sc = loc.Score(q, tau, r, predicted);
    EXPECT_EQ(r.best.segment, 0);
    EXPECT_TRUE(r.ambiguous);
    EXPECT_TRUE(sc.ambiguous);
    EXPECT_LT(sc.runner_up_chi2 - sc.chi2, 1e-9);
  }
  const Eigen::Vector3d dir(0.6, -0.8, 0.0);
  const Eigen::VectorXd unit = TauOfForce(model, q, 2, 0.5, dir);
  const Localisation r1 = loc.Localise(q, unit, noise);
  const LocalisationScore s1 = loc.Score(q, unit, r1, predicted);
  ASSERT_EQ(r1.best.segment, 2);
  const double gap_noise = r1.runner_up.chi2 - r1.best.chi2, gap_pred = s1.runner_up_chi2 - s1.chi2;
  std::printf("unit force: gap noise %.4g, gap predicted %.4g\n", gap_noise, gap_pred);
  ASSERT_GT(gap_noise, 20.0 * gap_pred);
  const double c = std::sqrt(0.5 / gap_pred);
  for (double scale : {c, 10.0 * c}) {
    SCOPED_TRACE("force " + std::to_string(scale) + " N");
    const Eigen::VectorXd tau = scale * unit;
    const Localisation r = loc.Localise(q, tau, noise);
    const LocalisationScore sc = loc.Score(q, tau, r, predicted);
    EXPECT_EQ(r.best.segment, 2);
    EXPECT_NEAR(r.best.s, 0.5, 1e-6);
    EXPECT_NEAR(sc.runner_up_chi2 - sc.chi2, scale * scale * gap_pred, 1e-6 * (1 + scale * scale * gap_pred));
    EXPECT_FALSE(r.ambiguous);
    EXPECT_EQ(sc.ambiguous, scale == c);
  }
}

}  // namespace
}  // namespace softdob
