// InferContact, FitAtPoint and CalibrateContactModelError (estimation/contact_inference.h):
// exact recovery of a normal force at a known point, the force models (friction 0, free
// force), the local frame's z axis as the backbone tangent, the credible set's coverage
// under noise (Monte Carlo), the degenerate first segment of a 2-coordinate arm, the
// model-error calibration and the options' validation.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "estimation/contact_inference.h"
#include "problems/kinematics.h"
#include "problems/model_io.h"
#include "tests/test_matchers.h"

namespace softdob {
namespace {

Model ReadDataModel(const std::string& name) {
  return ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/" + name + ".yaml");
}
const Model& PaperArm() {  // 3 segments x (dx, dy, dL), nq = 9
  static const Model m = ReadDataModel("paper_arm");
  return m;
}
const Model& SoftArm() {  // 3 segments x (dx, dy), nq = 6
  static const Model m = ReadDataModel("soft_arm");
  return m;
}

// A bent posture of the paper's arm (bends of 0.2-0.5 rad per segment at d = 20 mm).
Eigen::VectorXd BentArmPose() {
  Eigen::VectorXd q(9);
  q << 0.004, -0.006, 0.001, 0.007, 0.003, -0.0005, -0.005, 0.008, 0.0008;  // [m]
  return q;
}
// A bent posture of the soft arm (0.2-0.35 rad per segment at d = 15 mm).
Eigen::VectorXd SoftArmPose() {
  Eigen::VectorXd q(6);
  q << 0.004, -0.003, 0.003, 0.002, -0.004, 0.003;  // [m]
  return q;
}

struct BodyPoint {
  Eigen::Vector3d p;
  Eigen::Matrix3Xd jv;
  Eigen::Matrix3d r;
};
BodyPoint AtPoint(const Model& model, const Eigen::VectorXd& q, int segment, double s) {
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  BodyPoint b;
  b.p = CalcBodyPoint(model, q, kin, segment, s, &b.jv, nullptr, &b.r);
  return b;
}
// The force R (x1, x2, x3) at the point (x1, x2 normal to the backbone, x3 along it).
Eigen::Vector3d LocalForce(const BodyPoint& b, double x1, double x2, double x3 = 0.0) {
  return b.r * Eigen::Vector3d(x1, x2, x3);
}

double RelativeError(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
  return (got - want).norm() / want.norm();
}

// (a) A normal force at a known point of segments 2 and 3 of the paper's arm, noise-free,
// cov = 1e-8 I (0.1 mN): 9 equations for (s, x1, x2). The fractions are 0.2-0.3 cell from a
// cell centre (cells = 40: the centres are (k + 0.5) / 40), so the grid alone cannot return
// s; the golden-section refinement narrows its bracket (2 cells around the best) until it is
// under 1e-7 and the cost is exactly zero at the true s, so s comes back to < 1e-7
// (measured 4e-9 - 1.1e-8; checked at 1e-4, the brief's bound: a refinement that stops at the
// cell centre misses by >= 0.2 / 40 = 5e-3 and fails). At that s the force is the exact
// least-squares solution, right to the s error times |df/ds| / |f| (~1 per unit s):
// measured <= 1e-8, checked at 1e-6. Away from the point the residual is ~0.01 N against
// a 1e-4 N noise scale, so the posterior is the best cell alone: one segment, width 1/40
// < max_width, one force (no flag).
TEST(ContactInference, NormalForceAtKnownPointIsRecoveredExactly) {
  const Model& model = PaperArm();
  const Eigen::VectorXd q = BentArmPose();
  const Eigen::MatrixXd cov = 1e-8 * Eigen::MatrixXd::Identity(9, 9);
  const struct {
    int segment;
    double s, x1, x2;
  } cases[] = {{1, 10.8 / 40, 0.6, -0.4}, {1, 25.2 / 40, -0.3, 0.9}, {1, 33.8 / 40, 0.5, 0.5},
               {2, 6.2 / 40, 0.2, -0.7}, {2, 20.8 / 40, -0.8, -0.1}, {2, 35.3 / 40, 0.4, 0.6}};
  for (const auto& c : cases) {
    SCOPED_TRACE("segment " + std::to_string(c.segment + 1) + ", s " + std::to_string(c.s));
    const BodyPoint b = AtPoint(model, q, c.segment, c.s);
    const Eigen::Vector3d f = LocalForce(b, c.x1, c.x2);
    const Eigen::VectorXd tau = b.jv.transpose() * f;
    const ContactInference r = InferContact(model, q, tau, cov, ContactInferenceOptions{});
    EXPECT_EQ(r.best.segment, c.segment);
    EXPECT_NEAR(r.best.s, c.s, 1e-4);
    EXPECT_LT(RelativeError(r.best.force, f), 1e-6) << r.best.force.transpose();
    EXPECT_EQ(r.flags, kAmbiguityNone) << "set width " << r.set_width << ", segments "
                                       << r.set_segments << ", forces " << r.force_lo << ".."
                                       << r.force_hi;
    EXPECT_TRUE(r.InSet(c.segment + c.s));
    EXPECT_EQ(r.set_segment, c.segment);
  }
}

// (b) The force model takes the local frame's z axis as the backbone's tangent: R.col(2)
// from CalcBodyPoint must be dp/ds normalised. Central differences with h = 1e-5: the
// truncation error is h^2 / 6 |p'''| ~ 1e-10 / 6 * L theta^2 (< 1e-12 m for L = 0.11 m,
// theta <= 1 rad) and the rounding error eps |p| / h ~ 2e-16 * 0.35 / 1e-5 ~ 1e-11 m, both
// against |dp/ds| ~ L = 0.1 m, so ~1e-10 relative; checked at 1e-8. The frame of the
// segment's base instead of the point's is off by theta s ~ 0.1 rad and fails.
TEST(ContactInference, LocalZAxisIsTheBackboneTangent) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Model* model : {&PaperArm(), &SoftArm()}) {
    const int nq = model->nq();
    std::vector<Eigen::VectorXd> poses = {Eigen::VectorXd::Zero(nq),
                                          nq == 9 ? BentArmPose() : SoftArmPose()};
    for (int k = 0; k < 3; ++k) {  // random bends up to ~1 rad per segment, dL up to 2 mm
      Eigen::VectorXd q(nq);
      for (int a = 0; a < nq; ++a) q[a] = (nq == 9 && a % 3 == 2 ? 0.002 : 0.012) * u(rng);
      poses.push_back(q);
    }
    for (const Eigen::VectorXd& q : poses) {
      for (int seg = 0; seg < 3; ++seg) {
        for (double s : {0.05, 0.3, 0.7, 0.95}) {
          SCOPED_TRACE(model->name + " segment " + std::to_string(seg + 1) + " s " +
                       std::to_string(s));
          const double h = 1e-5;
          const Eigen::Vector3d d =
              AtPoint(*model, q, seg, s + h).p - AtPoint(*model, q, seg, s - h).p;
          const Eigen::Vector3d z = AtPoint(*model, q, seg, s).r.col(2);
          EXPECT_TRUE(testing::MatricesNear(z, d.normalized(), 1e-8));
        }
      }
    }
  }
}

// (c) The force models on one tau: a force with a tangential component (x3 = 0.4 N) on
// segment 3 of the paper's arm, noise-free.
//  - friction = 0: the reported force has no component along the tangent at the reported
//    point. The fitted x3 is exactly 0 and f = R (x1, x2, 0), so f . t is rounding
//    (~1e-16 |f|); checked at 1e-9 |f|. A fit that left x3 free would return ~0.4 N.
//  - free_force: the exact 3-D force at the exact point (4 unknowns, 9 equations, zero
//    residual at the truth), to the golden-section precision in s (~1e-9) times the
//    conditioning of the tangential column (the dL coordinates observe it): 1e-6 relative.
TEST(ContactInference, FrictionlessIsNormalAndFreeForceRecoversTheTangentialPart) {
  const Model& model = PaperArm();
  const Eigen::VectorXd q = BentArmPose();
  const Eigen::MatrixXd cov = 1e-8 * Eigen::MatrixXd::Identity(9, 9);
  const double s = 24.4 / 40;  // 0.1 cell from a cell centre
  const BodyPoint b = AtPoint(model, q, 2, s);
  const Eigen::Vector3d f = LocalForce(b, 0.3, -0.5, 0.4);
  const Eigen::VectorXd tau = b.jv.transpose() * f;

  ContactInferenceOptions frictionless;
  frictionless.friction = 0.0;
  const ContactInference r0 = InferContact(model, q, tau, cov, frictionless);
  const Eigen::Vector3d t0 = AtPoint(model, q, r0.best.segment, r0.best.s).r.col(2);
  EXPECT_LE(std::abs(r0.best.force.dot(t0)), 1e-9 * r0.best.force.norm())
      << "force " << r0.best.force.transpose() << " at segment " << r0.best.segment + 1
      << " s " << r0.best.s;
  EXPECT_GT(r0.best.force.norm(), 0.1);  // a real force, not the trivial zero one

  ContactInferenceOptions free;
  free.free_force = true;
  const ContactInference r1 = InferContact(model, q, tau, cov, free);
  EXPECT_EQ(r1.best.segment, 2);
  EXPECT_NEAR(r1.best.s, s, 1e-4);
  EXPECT_LT(RelativeError(r1.best.force, f), 1e-6) << r1.best.force.transpose();
  EXPECT_EQ(r1.dof, 9 - 3 - 1);
}

// A fixed SPD covariance shape with correlations (unit mean diagonal).
Eigen::MatrixXd CovarianceShape(int nq, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd a(nq, nq);
  for (int i = 0; i < nq * nq; ++i) a(i) = n01(rng);
  Eigen::MatrixXd c = a * a.transpose() / nq + Eigen::MatrixXd::Identity(nq, nq);
  return c * (nq / c.trace());
}

Eigen::VectorXd Draw(const Eigen::LLT<Eigen::MatrixXd>& llt, std::mt19937_64* rng) {
  std::normal_distribution<double> n01;
  Eigen::VectorXd z(llt.rows());
  for (int i = 0; i < z.size(); ++i) z[i] = n01(*rng);
  return llt.matrixL() * z;
}

// (d) Calibration of the credible set: tau = Jv^T f + e, e ~ N(0, cov), 300 draws of a
// normal force of 0.3-1 N in a random direction at a uniform random point of segments 2-3
// of the paper's arm at a random bent posture (the model is the truth: no model error),
// cov = (70 mN)^2 x a fixed correlated shape, default options. The 90 % set must contain the
// true arc in 0.90 +- 0.06 of the draws: the binomial sd is sqrt(0.09 / 300) = 0.017, so
// +-0.034 (2 sd) is sampling; the rest (another 0.026) is what the set's construction adds:
// it is made of whole cells of 1/40 segment length and takes cells until their mass reaches
// 0.9, so its mass is above 0.9 by up to one cell's (a set of a few cells: a few per cent),
// and a true point near a cell's edge is covered or not by a cell whose centre's likelihood
// stands for it. The signal-to-noise is chosen so the set is neither one cell nor a
// segment: the median width must lie in [0.05, 0.5] segment lengths (else the test does not
// test the set's size against the noise). Measured: 0.91 here, 0.898 over 4000 draws, median
// width 0.15; a likelihood off by 2x in either direction (cov / 2 or 2 cov passed to
// InferContact) gives 0.80 and 0.967 and fails.
TEST(ContactInference, CredibleSetCoversTheTruePointAtItsLevel) {
  const Model& model = PaperArm();
  const Eigen::MatrixXd cov = 4.9e-3 * CovarianceShape(9, 5);
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int draws = 300;
  int covered = 0, flagged = 0;
  std::vector<double> widths;
  for (int k = 0; k < draws; ++k) {
    Eigen::VectorXd q = BentArmPose();
    for (int a = 0; a < 9; ++a) q[a] *= 0.5 + u01(rng);
    const int segment = 1 + static_cast<int>(2.0 * u01(rng));
    const double s = u01(rng);
    const double phi = 2.0 * M_PI * u01(rng), mag = 0.3 + 0.7 * u01(rng);
    const BodyPoint b = AtPoint(model, q, segment, s);
    const Eigen::VectorXd tau =
        b.jv.transpose() * LocalForce(b, mag * std::cos(phi), mag * std::sin(phi)) +
        Draw(llt, &rng);
    const ContactInference r = InferContact(model, q, tau, cov, ContactInferenceOptions{});
    covered += r.InSet(segment + s) ? 1 : 0;
    flagged += r.ambiguous() ? 1 : 0;
    widths.push_back(r.set_width);
  }
  std::nth_element(widths.begin(), widths.begin() + draws / 2, widths.end());
  const double median_width = widths[draws / 2];
  const double coverage = static_cast<double>(covered) / draws;
  std::printf("coverage %.4f, median set width %.4f, flagged %d of %d\n", coverage, median_width,
              flagged, draws);
  EXPECT_GE(median_width, 0.05);
  EXPECT_LE(median_width, 0.5);
  EXPECT_NEAR(coverage, 0.90, 0.06);
}

// (e) The soft arm has 2 coordinates per segment: a normal force (2 unknowns) on segment 1
// meets 2 equations at every s, so every point of segment 1 explains tau exactly and the
// posterior is flat there. The result must say so: flagged (wide: the set covers ~0.9 of
// segment 1, far over max_width = 0.25), width >= 0.5, and the force range over the set
// brackets the true force (the set holds points on both sides of s = 0.5, and |f| falls
// with the lever arm).
TEST(ContactInference, FirstSegmentOfTwoCoordinateArmIsFlaggedWithTheForceRange) {
  const Model& model = SoftArm();
  const Eigen::VectorXd q = SoftArmPose();
  const BodyPoint b = AtPoint(model, q, 0, 0.5);
  const Eigen::Vector3d f = LocalForce(b, 0.08, -0.05);
  const Eigen::VectorXd tau = b.jv.transpose() * f;
  const Eigen::MatrixXd cov = 1e-8 * Eigen::MatrixXd::Identity(6, 6);
  const ContactInference r = InferContact(model, q, tau, cov, ContactInferenceOptions{});
  EXPECT_NE(r.flags, kAmbiguityNone);
  EXPECT_TRUE(r.flags & kAmbiguityWide) << "flags " << r.flags;
  EXPECT_GE(r.set_width, 0.5);
  EXPECT_LE(r.force_lo, f.norm());
  EXPECT_GE(r.force_hi, f.norm());
  EXPECT_TRUE(r.InSet(0.5));
  std::printf("set width %.3f over %d segment(s), forces %.4g..%.4g N (true %.4g), flags %d\n",
              r.set_width, r.set_segments, r.force_lo, r.force_hi, f.norm(), r.flags);
}

// Known contacts on the paper's arm: a normal force of 0.3-1 N at a random point of any
// segment (s in [0.2, 1]), cov = (30 mN)^2 x a fixed shape, tau = Jv^T f + e with
// e ~ N(0, c cov), c = noise_scale + k^2 d2 / nq and d2 = tau_signal^T cov^-1 tau_signal
// (the signal's; the library uses the noisy tau's, larger by ~nq c, 2c sqrt(d2) on average
// ~0 but spread: well under 1 % of d2 where kappa matters, d2 > 1e3).
std::vector<KnownContact> KnownContacts(int n, double k, double noise_scale, unsigned seed) {
  const Model& model = PaperArm();
  const Eigen::MatrixXd cov = 9e-4 * CovarianceShape(9, 7);
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<KnownContact> out;
  for (int i = 0; i < n; ++i) {
    KnownContact c;
    c.q = BentArmPose();
    for (int a = 0; a < 9; ++a) c.q[a] *= 0.5 + u01(rng);
    c.segment = static_cast<int>(3.0 * u01(rng));
    c.s = 0.2 + 0.8 * u01(rng);
    const double phi = 2.0 * M_PI * u01(rng), mag = 0.3 + 0.7 * u01(rng);
    const BodyPoint b = AtPoint(model, c.q, c.segment, c.s);
    const Eigen::VectorXd signal =
        b.jv.transpose() * LocalForce(b, mag * std::cos(phi), mag * std::sin(phi));
    const double d2 = signal.dot(llt.solve(signal));
    c.tau = signal + std::sqrt(noise_scale + k * k * d2 / 9.0) * Draw(llt, &rng);
    c.cov = cov;
    out.push_back(c);
  }
  return out;
}

// (f) The model-error calibration. With friction = 0 the fit at a known point has 2
// parameters, so chi2 / c is chi-square(7) for the right kappa. Here d2 ranges over
// 1.5e2-1e5 (10 %-90 %, median 1.6e4: a proximal point moves few coordinates), so for
// k = 0.05 c ranges over 1.04-30 and the calibration must weigh contacts by their own d2.
// Over 30 other seeds the recovered kappa is 0.0499 +- 0.0010 (sd, 1.9 %), so 15 % is ~8 sd;
// a d2 without the 1 / nq gives kappa / 3 and fails. The bisection (200 halvings of a log
// bracket) makes mean_inflated equal dof to rounding (checked at 1e-9 relative).
TEST(ContactInference, ModelErrorCalibrationRecoversKappa) {
  ContactInferenceOptions o;
  o.friction = 0.0;
  const double k = 0.05;
  const ContactModelErrorCalibration cal =
      CalibrateContactModelError(PaperArm(), KnownContacts(400, k, 1.0, 11), o);
  std::printf("kappa %.5f (true %.3f), mean chi2 %.3f, dof %d\n", cal.kappa, k, cal.mean_chi2,
              cal.dof);
  EXPECT_EQ(cal.contacts, 400);
  EXPECT_EQ(cal.dof, 7);
  EXPECT_NEAR(cal.kappa, k, 0.15 * k);
  EXPECT_NEAR(cal.mean_inflated, 7.0, 7e-9);
  EXPECT_GT(cal.mean_chi2, 7.0);
}

// No model error: kappa is exactly 0 when the mean chi2 does not exceed dof. Zero noise
// (chi2 is rounding, ~1e-20) and noise of half cov (mean chi2 = 3.5 +- 0.1 for 400 draws,
// far below 7), and no contacts at all.
TEST(ContactInference, ModelErrorIsZeroWithoutOverdispersion) {
  ContactInferenceOptions o;
  o.friction = 0.0;
  const ContactModelErrorCalibration exact =
      CalibrateContactModelError(PaperArm(), KnownContacts(400, 0.0, 0.0, 12), o);
  EXPECT_EQ(exact.kappa, 0.0);
  EXPECT_LT(exact.mean_chi2, 1e-6);
  EXPECT_EQ(exact.mean_inflated, exact.mean_chi2);
  const ContactModelErrorCalibration under =
      CalibrateContactModelError(PaperArm(), KnownContacts(400, 0.0, 0.5, 13), o);
  EXPECT_EQ(under.kappa, 0.0);
  EXPECT_NEAR(under.mean_chi2, 3.5, 0.5);
  const ContactModelErrorCalibration none = CalibrateContactModelError(PaperArm(), {}, o);
  EXPECT_EQ(none.contacts, 0);
  EXPECT_EQ(none.kappa, 0.0);
}

// (g) Options: each bound on its own, and the defaults.
TEST(ContactInference, OptionsValidation) {
  std::string e;
  EXPECT_TRUE(ContactInferenceOptions{}.IsValid(&e)) << e;
  auto rejects = [](auto change, const std::string& field) {
    ContactInferenceOptions o;
    change(&o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << field;
    EXPECT_NE(error.find(field), std::string::npos) << error;
  };
  rejects([](ContactInferenceOptions* o) { o->cells = 3; }, "cells");
  rejects([](ContactInferenceOptions* o) { o->cells = 0; }, "cells");
  rejects([](ContactInferenceOptions* o) { o->level = 0.0; }, "level");
  rejects([](ContactInferenceOptions* o) { o->level = 1.0; }, "level");
  rejects([](ContactInferenceOptions* o) { o->level = NAN; }, "level");
  rejects([](ContactInferenceOptions* o) { o->friction = -0.1; }, "friction");
  rejects([](ContactInferenceOptions* o) { o->friction = INFINITY; }, "friction");
  rejects([](ContactInferenceOptions* o) { o->model_error = -1e-3; }, "model_error");
  rejects([](ContactInferenceOptions* o) { o->max_width = 0.0; }, "max_width");
  rejects([](ContactInferenceOptions* o) { o->max_width = -0.5; }, "max_width");
  rejects([](ContactInferenceOptions* o) { o->max_force_spread = 0.99; }, "max_force_spread");
  rejects([](ContactInferenceOptions* o) { o->max_force_spread = NAN; }, "max_force_spread");
  ContactInferenceOptions edge;  // the boundaries that are allowed
  edge.cells = 4;
  edge.friction = 0.0;
  edge.max_force_spread = 1.0;
  EXPECT_TRUE(edge.IsValid(&e)) << e;
}

}  // namespace
}  // namespace softdob
