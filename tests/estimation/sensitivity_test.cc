// The sensitivity map (estimation/sensitivity.h): the non-central chi-square against its
// closed form, the map's algebra, and its promise checked on the change test itself: a load
// at the map's level is detected within the stated time with the stated probability.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimation/change_test.h"
#include "estimation/sensitivity.h"
#include "problems/kinematics.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

double NormalTail(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }

// dof 1: X = (Z + sqrt(lambda))^2, so P(X > x) = Q(sqrt x - sqrt lambda) + Q(sqrt x + sqrt lambda).
TEST(Sensitivity, NoncentralChiSquareMatchesTheOneDofClosedForm) {
  for (double lambda : {0.0, 0.5, 4.0, 30.0, 200.0}) {
    for (double x : {0.1, 2.0, 10.0, 40.0}) {
      const double want = NormalTail(std::sqrt(x) - std::sqrt(lambda)) + NormalTail(std::sqrt(x) + std::sqrt(lambda));
      EXPECT_NEAR(NoncentralChiSquareSurvival(x, 1, lambda), want, 1e-10) << lambda << " " << x;
    }
  }
  const double l = NoncentralityForPower(20.0, 6, 0.95);
  EXPECT_NEAR(NoncentralChiSquareSurvival(20.0, 6, l), 0.95, 1e-9);
}

// At the best direction's force the load's non-centrality is lambda*, and the worst
// direction needs more force.
TEST(Sensitivity, TheMapsForceGivesTheNoncentralityOfItsPower) {
  const Model model = testing::PaperModel();
  const Eigen::VectorXd q = 0.3 * Eigen::VectorXd::LinSpaced(model.nq(), -0.01, 0.01);
  Eigen::MatrixXd C = 1e-4 * Eigen::MatrixXd::Identity(model.nq(), model.nq());
  C(0, 1) = C(1, 0) = 3e-5;
  const double threshold = 25.0;
  const std::vector<SensitivityPoint> map = CalcSensitivity(model, q, C, threshold, 0.95, 4);
  ASSERT_EQ(map.size(), 4u * model.num_segments());
  const double lambda = NoncentralityForPower(threshold, model.nq(), 0.95);
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  for (const SensitivityPoint& p : map) {
    ASSERT_LE(p.f_best, p.f_worst);
    Matrix3X<double> jv;
    Eigen::Matrix3d r;
    CalcBodyPoint(model, q, kin, p.segment, p.s, &jv, nullptr, &r);
    // The largest non-centrality over unit normals at f_best is lambda*.
    double best = 0.0;
    for (int k = 0; k < 360; ++k) {
      const double phi = k * M_PI / 180.0;
      const Eigen::Vector3d d = std::cos(phi) * r.col(0) + std::sin(phi) * r.col(1);
      const Eigen::VectorXd tau = jv.transpose() * d * p.f_best;
      best = std::max(best, tau.dot(C.ldlt().solve(tau)));
    }
    EXPECT_NEAR(best, lambda, 1e-3 * lambda) << p.segment << " " << p.s;
  }
}

// The promise on the test itself: tau_hat's noise model of change_test_test.cc, a load whose
// non-centrality under OnsetWindowCovariance is lambda* for 0.4 s, applied 200 times: the
// change test detects it within 0.4 s + one block in at least 95 % (minus three binomial
// standard errors, 4.6 %) of the trials. A covariance formula too small or too large moves
// the rate away from 0.95 (too large: the test does better, and the map is too pessimistic:
// the rate's upper bound 0.995 catches a map more than ~2x too high in lambda).
TEST(Sensitivity, ALoadAtTheMapsLevelIsDetectedWithTheStatedProbability) {
  constexpr int nq = 3;
  const double h = 0.01, gamma = 2.0, within = 0.4;
  const Eigen::MatrixXd P = 1e-4 * Eigen::MatrixXd::Identity(nq, nq);
  DetectorOptions o;
  o.white_noise = Eigen::VectorXd::Constant(nq, 2e-5);
  o.motion_settle = 0.0;
  const double threshold = UnionBoundThreshold(o, nq);
  const Eigen::MatrixXd C = OnsetWindowCovariance(o, P, gamma, h, within);
  const double lambda = NoncentralityForPower(threshold, nq, 0.95);
  const Eigen::Vector3d dir(1.0, -0.5, 0.3);
  const Eigen::Vector3d load = dir * std::sqrt(lambda / dir.dot(C.ldlt().solve(dir)));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  const double a = std::exp(-gamma * h);
  int detected = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    ContactDetector d(nq, o);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(nq), tau(nq), q = Eigen::VectorXd::Zero(nq);
    const double t_on = 3.0 + 0.013 * (trial % 5);  // onsets at different phases of the blocks
    bool hit = false;
    for (int k = 0; k * h < t_on + within + 0.05 + 1e-9; ++k) {
      const double t = k * h;
      const Eigen::Vector3d l = t > t_on ? load : Eigen::Vector3d::Zero();
      for (int i = 0; i < nq; ++i) {
        x[i] = a * x[i] + (1 - a) * l[i] + std::sqrt((1 - a * a) * P(i, i)) * n01(rng);
        tau[i] = x[i] + std::sqrt(o.white_noise[i]) * n01(rng);
      }
      const DetectorSample s = d.Update(t, q, tau, P, P, gamma);
      if (s.event_declared && t > t_on) hit = true;
    }
    detected += hit;
  }
  const double rate = double(detected) / trials;
  RecordProperty("rate", std::to_string(rate));
  EXPECT_GE(rate, 0.95 - 0.046);
  EXPECT_LE(rate, 0.995);
}

}  // namespace
}  // namespace softdob
