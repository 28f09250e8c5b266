// The online Estimator (estimation/estimator.h): the same numbers as its parts composed by
// hand, a known contact found, ended and localised, Reset and Finish, rejected samples and
// option errors. Its allocations: tests/estimation/allocation_test.cc.

#include "estimation/estimator.h"

#include <gtest/gtest.h>

#include <random>

#include "problems/errors.h"
#include "problems/kinematics.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

constexpr double kNoise = 2e-4;  // [m] motion-capture noise on q
constexpr double kGamma = 2.0;   // [1/s]
constexpr double kOn = 3.0, kOff = 9.0;  // [s] the contact
constexpr int kSegment = 2;
constexpr double kS = 0.6;

Eigen::VectorXd TauOfForce(const Model& model, const Eigen::VectorXd& q, int segment, double s,
                           const Eigen::Vector3d& f) {
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Eigen::Matrix3Xd jv;
  CalcBodyPoint(model, q, kin, segment, s, &jv);
  return jv.transpose() * f;
}

QuasiStaticLog AddNoise(QuasiStaticLog log, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, kNoise);
  for (Eigen::Index i = 0; i < log.q.size(); ++i) log.q.data()[i] += n(rng);
  return log;
}

// The quasi-static arm of eq. (2) under constant u with a force f at (kSegment, kS) from kOn
// to kOff. tau_ext = Jc(q_load)^T f at the loaded rest posture (two passes), so the stream
// is consistent with a point force where the estimator sees it.
QuasiStaticLog ContactStream(const Model& model, double duration, unsigned seed) {
  const Eigen::VectorXd u = testing::PaperInput();
  const Eigen::Vector3d f(0.04, -0.03, 0.02);  // [N]
  QuasiStaticOptions o;
  o.duration = 10.0;
  o.step = 5e-3;  // RK4 on a smooth plant (time constant D / K = 1 s): error ~1e-10
  const QuasiStaticLog rest = SimulateQuasiStatic(
      model, Eigen::VectorXd::Zero(model.nq()), [u](double) { return u; },
      [&](double) { return Eigen::VectorXd::Zero(model.nq()).eval(); }, o);
  Eigen::VectorXd q_load = rest.q.bottomRows(1).transpose();
  Eigen::VectorXd tau = TauOfForce(model, q_load, kSegment, kS, f);
  for (int pass = 0; pass < 2; ++pass) {
    const QuasiStaticLog loaded = SimulateQuasiStatic(
        model, q_load, [u](double) { return u; }, [tau](double) { return tau; }, o);
    q_load = loaded.q.bottomRows(1).transpose();
    tau = TauOfForce(model, q_load, kSegment, kS, f);
  }
  o.duration = duration;
  const Eigen::VectorXd q0 = rest.q.bottomRows(1).transpose();
  return AddNoise(SimulateQuasiStatic(
                      model, q0, [u](double) { return u; },
                      [tau](double t) {
                        return (t >= kOn && t < kOff ? tau : Eigen::VectorXd::Zero(tau.size()))
                            .eval();
                      },
                      o),
                  seed);
}

// Contact-free holds of three inputs, 8 s each, twice (the covariance calibration's log).
QuasiStaticLog CalibrationStream(const Model& model, unsigned seed) {
  const Eigen::VectorXd u0 = testing::PaperInput();
  QuasiStaticOptions o;
  o.duration = 48.0;
  o.step = 5e-3;
  return AddNoise(SimulateQuasiStatic(
                      model, Eigen::VectorXd::Zero(model.nq()),
                      [u0](double t) { return (u0 * (1.0 + 0.5 * (int(t / 8.0) % 3))).eval(); },
                      [&](double) { return Eigen::VectorXd::Zero(model.nq()).eval(); }, o),
                  seed);
}

EstimatorOptions DetectingOptions(const Model& model) {
  EstimatorOptions o;
  o.observer = ObserverKind::kConstant;
  o.gamma0 = kGamma;
  o.points = {{kSegment, kS}, {1, 1.0}};
  // OFF at the 90 % quantile: with the default median the correlated contact-free
  // statistic (correlation time 1 / gamma = min_off_duration) keeps crossing OFF and the
  // event outlasts the release by many seconds.
  o.detector.release_rate = 0.1;
  const QuasiStaticLog cal = CalibrationStream(model, 7);
  CovarianceCalibrationOptions co;
  co.u_tolerance = 1e-9;
  o.covariance = CalibrateEstimatorCovariance(model, o, cal.t, cal.q, cal.u, co).model;
  return o;
}

// Every output of the Estimator equals the parts composed by hand in the order the header
// gives (observer, map, covariance, detector, localiser). Catches a wrong gain, a point
// mapped at the wrong place, a covariance at another gamma, the detector fed the wrong
// sample, or a localisation with another covariance. Exact: the same operations.
TEST(Estimator, EqualsItsPartsComposedByHand) {
  const Model model = testing::PaperModel();
  const EstimatorOptions o = DetectingOptions(model);
  const QuasiStaticLog log = ContactStream(model, 14.0, 11);
  Estimator est(model, o);
  auto obs = MakeConstantGainObserver(model, kGamma);
  CartesianForceMapper mapper(model);
  TauCovariancePredictor predictor(*o.covariance, nullptr);
  ASSERT_TRUE(o.covariance->has_motion_term());  // the calibration's steps give it one
  MotionFeatures motion(model.nq(), o.covariance->motion_filter);
  ContactDetector detector(model.nq(), o.detector);
  Eigen::MatrixXd cov;
  Eigen::VectorXd q, u;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    q = log.q.row(k).transpose();
    u = log.u.row(k).transpose();
    const EstimatorOutput& out = est.Update(log.t[k], q, u);
    ASSERT_EQ(k == 0 ? obs->Reset(log.t[k], q, u) : obs->Update(log.t[k], q, u), out.status);
    const Estimate& e = obs->estimate();
    ASSERT_EQ(out.estimate->tau_hat, e.tau_hat) << "k " << k;
    for (int p = 0; p < 2; ++p) {
      const CartesianForce f = mapper.Map(q, e.tau_hat, o.points[p].segment, o.points[p].s);
      ASSERT_EQ(out.forces[p].force, f.force) << "k " << k << " point " << p;
    }
    predictor.Calc(q, u, e.gamma, motion.Update(log.t[k], q, e.gamma), &cov);
    ASSERT_EQ(out.tau_cov, cov) << "k " << k;
    ASSERT_EQ(out.force_cov[0], CalcForceCovariance(&mapper, q, kSegment, kS, cov));
    const Eigen::MatrixXd noise = 0.5 * e.gamma * o.covariance->noise_intensity;
    const DetectorSample d = detector.Update(log.t[k], q, e.tau_hat, cov, noise, e.gamma);
    ASSERT_EQ(out.detection.statistic, d.statistic) << "k " << k;
    ASSERT_EQ(out.detection.in_contact, d.in_contact) << "k " << k;
  }
  est.Finish();
  detector.Finish();
  ASSERT_EQ(est.events().size(), detector.events().size());
  ASSERT_GE(est.events().size(), 1u);
  ContactLocaliser localiser(model);
  for (size_t i = 0; i < est.events().size(); ++i) {
    const ContactEvent& ev = detector.events()[i];
    EXPECT_EQ(est.events()[i].event.t_start, ev.t_start);
    EXPECT_EQ(est.events()[i].event.t_end, ev.t_end);
    const double dk = ev.decay_to_peak;
    const Eigen::MatrixXd cc =
        (1.0 + dk * dk) * 0.5 * o.covariance->gamma * o.covariance->noise_intensity;
    const Localisation L = localiser.Localise(ev.peak_q, ev.ContactTau(), cc);
    EXPECT_EQ(est.events()[i].localisation.best.segment, L.best.segment);
    EXPECT_EQ(est.events()[i].localisation.best.s, L.best.s);
  }
}

// A known point force on segment 3 for 6 s: one event, declared within min_duration + a
// few samples of the onset, reported closed at exactly one Update within 3 / gamma +
// min_off_duration of the release (Theorem 1's decay), localised to the right segment and
// fraction with the right force. Catches events never closed or closed twice, a closed
// event not reported in the output, a localisation of the total rather than the contact's
// part, and a detector fed a covariance it does not match (false events or a miss).
TEST(Estimator, FindsEndsAndLocalisesAKnownContact) {
  const Model model = testing::PaperModel();
  Estimator est(model, DetectingOptions(model));
  const QuasiStaticLog log = ContactStream(model, 14.0, 12);
  int closed_at = -1, closed_reports = 0;
  Eigen::VectorXd q, u;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    q = log.q.row(k).transpose();
    u = log.u.row(k).transpose();
    const EstimatorOutput& out = est.Update(log.t[k], q, u);
    ASSERT_EQ(out.status, UpdateStatus::kOk);
    if (out.closed_event >= 0) {
      ++closed_reports;
      closed_at = static_cast<int>(k);
      EXPECT_EQ(out.closed_event, 0);
    }
  }
  EXPECT_EQ(est.Finish(), -1);  // nothing left open
  ASSERT_EQ(est.events().size(), 1u);
  ASSERT_EQ(closed_reports, 1);
  const LocalisedEvent& le = est.events()[0];
  EXPECT_GE(le.event.t_detect, kOn);
  EXPECT_LT(le.event.t_detect, kOn + est.options().detector.min_duration + 0.3);
  // Theorem 1: after the release tau_hat decays as exp(-gamma t), so d2 falls from its peak
  // to OFF in ln(peak / OFF) / (2 gamma); the event ends min_off_duration later, plus the
  // time until the contact-free statistic (correlated over 1 / gamma) stays below OFF for
  // that long: allowed 1.5 s (1.1-1.2 s on these seeds).
  const double off = est.detector()->off_threshold();
  EXPECT_GT(le.event.t_end, kOff);
  EXPECT_LT(le.event.t_end, kOff + std::log(le.event.peak_statistic / off) / (2 * kGamma) +
                                est.options().detector.min_off_duration + 1.5);
  EXPECT_GE(log.t[closed_at], le.event.t_end);
  ASSERT_TRUE(le.localised);
  EXPECT_EQ(le.localisation.best.segment, kSegment);
  EXPECT_NEAR(le.localisation.best.s, kS, 0.1);
  EXPECT_NEAR(le.localisation.best.force.norm(), Eigen::Vector3d(0.04, -0.03, 0.02).norm(), 0.01);
}

// Each localised event also carries the noise-weighted solution scored under the predicted
// covariance (issue 22): with the default kNoise the segment, point and force are unchanged
// and LocalisedEvent::predicted is ContactLocaliser::Score of that solution under
// Sigma(t_peak) + d^2 gamma W / 2 (by hand; catches the noise covariance or the peak's
// Sigma alone); with kPredicted it equals the localiser's own chi2 and ambiguity exactly.
TEST(Estimator, ScoresTheLocalisationUnderThePredictedCovariance) {
  const Model model = testing::PaperModel();
  const QuasiStaticLog log = ContactStream(model, 14.0, 12);
  EstimatorOptions o = DetectingOptions(model);
  auto run = [&](LocalisationCovariance kind) {
    o.localisation_covariance = kind;
    auto est = std::make_unique<Estimator>(model, o);
    for (Eigen::Index k = 0; k < log.t.size(); ++k) {
      est->Update(log.t[k], log.q.row(k).transpose(), log.u.row(k).transpose());
    }
    est->Finish();
    return est;
  };
  const auto noise = run(LocalisationCovariance::kNoise);
  const auto predicted = run(LocalisationCovariance::kPredicted);
  ASSERT_EQ(noise->events().size(), 1u);
  ASSERT_EQ(predicted->events().size(), 1u);
  const ContactLocaliser localiser(model);
  {
    const LocalisedEvent& le = noise->events()[0];
    const double d = le.event.decay_to_peak;
    const Eigen::MatrixXd sigma =
        le.event.peak_cov + d * d * 0.5 * o.covariance->gamma * o.covariance->noise_intensity;
    const LocalisationScore sc =
        localiser.Score(le.event.peak_q, le.event.ContactTau(), le.localisation, sigma);
    EXPECT_EQ(le.localisation.best.segment, kSegment);
    EXPECT_EQ(le.predicted.chi2, sc.chi2);
    EXPECT_EQ(le.predicted.dof, model.nq() - 4);
    EXPECT_EQ(le.predicted.p_value, sc.p_value);
    EXPECT_EQ(le.predicted.ambiguous, sc.ambiguous);
    // Sigma >= the noise part, so chi2 can only drop; on this stream (the plant is the
    // model, no model error) the two are nearly the same.
    EXPECT_LE(le.predicted.chi2, le.localisation.best.chi2 * (1 + 1e-12));
  }
  const LocalisedEvent& lp = predicted->events()[0];
  EXPECT_EQ(lp.predicted.chi2, lp.localisation.best.chi2);
  EXPECT_EQ(lp.predicted.ambiguous, lp.localisation.ambiguous);
  EXPECT_EQ(lp.predicted.runner_up_chi2, lp.localisation.runner_up.chi2);
  EXPECT_EQ(lp.predicted.p_value, ChiSquareSurvival(lp.localisation.best.chi2, lp.predicted.dof));
}

// Reset forgets everything: a replay gives the same outputs and events bit for bit (catches
// state that survives Reset: the observer's, the detector's, the event list). Finish closes
// an event still open at the end of a stream and localises it.
TEST(Estimator, ResetReplaysAndFinishClosesAnOpenEvent) {
  const Model model = testing::PaperModel();
  Estimator est(model, DetectingOptions(model));
  const QuasiStaticLog log = ContactStream(model, 7.0, 13);  // ends during the contact
  std::vector<Eigen::VectorXd> first;
  Eigen::VectorXd q, u;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) est.Reset();
    for (Eigen::Index k = 0; k < log.t.size(); ++k) {
      q = log.q.row(k).transpose();
      u = log.u.row(k).transpose();
      const EstimatorOutput& out = est.Update(log.t[k], q, u);
      if (pass == 0) first.push_back(out.estimate->tau_hat);
      if (pass == 1) ASSERT_EQ(out.estimate->tau_hat, first[k]) << "k " << k;
      EXPECT_EQ(out.closed_event, -1);
    }
    ASSERT_TRUE(est.events().empty());
    EXPECT_EQ(est.Finish(), 0);
    ASSERT_EQ(est.events().size(), 1u);
    EXPECT_FALSE(est.events()[0].event.open);
    EXPECT_EQ(est.events()[0].event.t_end, log.t[log.t.size() - 1]);
    EXPECT_TRUE(est.events()[0].localised);
    EXPECT_EQ(est.events()[0].localisation.best.segment, kSegment);
  }
}

// A rejected sample (NaN in q, or a repeated time) inside a contact holds every output and
// reaches neither the map nor the detector (whose Cholesky and increasing-time CHECKs would
// abort); the event is still found once, and the next sample goes on. Catches forces mapped
// at a non-finite posture and a detector fed a held sample.
TEST(Estimator, RejectedSampleHoldsEveryOutput) {
  const Model model = testing::PaperModel();
  Estimator est(model, DetectingOptions(model));
  const QuasiStaticLog log = ContactStream(model, 14.0, 12);
  Eigen::VectorXd q, u;
  double statistic = 0.0;
  Eigen::Vector3d force;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    q = log.q.row(k).transpose();
    u = log.u.row(k).transpose();
    const bool nan = k == 500, repeat = k == 600;
    if (nan) q[0] = std::nan("");
    const EstimatorOutput& out = est.Update(repeat ? log.t[k - 1] : log.t[k], q, u);
    if (nan || repeat) {
      EXPECT_NE(out.status, UpdateStatus::kOk) << "k " << k;
      EXPECT_EQ(out.detection.statistic, statistic) << "k " << k;
      EXPECT_EQ(out.forces[0].force, force) << "k " << k;
      EXPECT_TRUE(out.detection.in_contact);
    } else {
      ASSERT_EQ(out.status, UpdateStatus::kOk) << "k " << k;
    }
    statistic = out.detection.statistic;
    force = out.forces[0].force;
  }
  est.Finish();
  EXPECT_EQ(est.rejected_samples(), 2);
  ASSERT_EQ(est.events().size(), 1u);
  EXPECT_EQ(est.events()[0].localisation.best.segment, kSegment);
}

// Bad options are InputError naming the field, before any sample.
TEST(Estimator, RefusesInconsistentOptions) {
  const Model model = testing::PaperModel();
  auto message = [&](const EstimatorOptions& o) -> std::string {
    try {
      Estimator est(model, o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EstimatorOptions o;
  o.observer = ObserverKind::kLearned;
  EXPECT_NE(message(o).find("gp"), std::string::npos) << message(o);
  o = {};
  o.gamma0 = -1.0;
  EXPECT_NE(message(o).find("gamma0"), std::string::npos) << message(o);
  o = {};
  o.points = {{3, 0.5}};  // 0-based: segment 3 does not exist on a 3-segment arm
  EXPECT_NE(message(o).find("points[0]"), std::string::npos) << message(o);
  o = {};
  o.points = {{1, 1.5}};
  EXPECT_NE(message(o).find("points[0]"), std::string::npos) << message(o);
  o = {};
  TauCovarianceModel c;
  c.gamma = 1.0;
  c.noise_intensity = c.model_error = Eigen::MatrixXd::Identity(4, 4);
  o.covariance = c;
  EXPECT_NE(message(o).find("covariance"), std::string::npos) << message(o);
  o.covariance->noise_intensity = o.covariance->model_error = Eigen::MatrixXd::Identity(6, 6);
  EXPECT_EQ(message(o), "");
}

}  // namespace
}  // namespace softdob
