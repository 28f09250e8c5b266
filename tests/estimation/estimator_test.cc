// The online Estimator (estimation/estimator.h): the same numbers as its parts composed by
// hand, a known contact found, ended and localised, Reset and Finish, rejected samples and
// option errors. Its allocations: tests/estimation/allocation_test.cc.

#include "estimation/estimator.h"

#include <gtest/gtest.h>

#include <limits>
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
  // event outlasts the release by many seconds. These tests are the threshold test's.
  o.detector.method = DetectionMethod::kThreshold;
  o.detector.release_rate = 0.1;
  const QuasiStaticLog cal = CalibrationStream(model, 7);
  CovarianceCalibrationOptions co;
  co.u_tolerance = 1e-9;
  o.covariance = CalibrateEstimatorCovariance(model, o, cal.t, cal.q, cal.u, co).model;
  return o;
}

// Every output of the Estimator equals the parts composed by hand in the order the header
// gives (observer, map, covariance, detector, contact load, inference). Catches a wrong gain,
// a point mapped at the wrong place, a covariance at another gamma, the detector or the
// contact load fed the wrong sample, a load over another window or against another
// baseline (not_before: the previous event's end), an inference with another covariance,
// a score under another covariance, and refinements made at other samples or from another
// window. Exact: the same operations.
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
  ContactLoadTracker tracker(model.nq(), o.contact_load);
  const Eigen::MatrixXd& w = o.covariance->noise_intensity;
  // The contact load of the hand detector's event i at its peak so far (not_before: the
  // previous event's end).
  auto load_of = [&](size_t i) {
    const std::vector<ContactEvent>& ev = detector.events();
    const double not_before = i > 0 ? ev[i - 1].t_end : -std::numeric_limits<double>::infinity();
    return tracker.Load(ev[i].t_start, ev[i].t_peak, not_before, w,
                        i > 0 ? ev[i - 1].t_peak : std::numeric_limits<double>::quiet_NaN());
  };
  Eigen::MatrixXd cov;
  Eigen::VectorXd q, u;
  int refinements = 0;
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
    tracker.Push(log.t[k], q, e.tau_hat, e.gamma);
    if (!out.refined) continue;
    // A refinement: the open event's load up to this sample, inferred under kNoise.
    ++refinements;
    ASSERT_FALSE(detector.events().empty());
    ASSERT_TRUE(detector.events().back().open) << "k " << k;
    const ContactLoad load = load_of(detector.events().size() - 1);
    const ContactInference inf =
        InferContact(model, load.q, load.tau, load.noise_cov, o.inference);
    ASSERT_FALSE(est.open_history().empty());
    const LocalisedForceSample& h = est.open_history().back();
    EXPECT_EQ(h.t, log.t[k]);
    EXPECT_EQ(h.t_from, load.t_from);
    EXPECT_EQ(h.t_to, load.t_to);
    EXPECT_EQ(h.segment, inf.best.segment) << "k " << k;
    EXPECT_EQ(h.s, inf.best.s) << "k " << k;
    EXPECT_EQ(h.force, inf.best.force) << "k " << k;
    EXPECT_FALSE(h.final);
  }
  EXPECT_GE(refinements, 2);  // at the declaration and at least once while open
  est.Finish();
  detector.Finish();
  ASSERT_EQ(est.events().size(), detector.events().size());
  ASSERT_GE(est.events().size(), 1u);
  const ContactLocaliser localiser(model, o.localisation);
  for (size_t i = 0; i < est.events().size(); ++i) {
    SCOPED_TRACE("event " + std::to_string(i + 1));
    const LocalisedEvent& le = est.events()[i];
    const ContactEvent& ev = detector.events()[i];
    EXPECT_EQ(le.event.t_start, ev.t_start);
    EXPECT_EQ(le.event.t_end, ev.t_end);
    const ContactLoad load = load_of(i);
    ASSERT_TRUE(load.valid);
    ASSERT_TRUE(le.localised);
    EXPECT_EQ(le.load.t_from, load.t_from);
    EXPECT_EQ(le.load.t_to, load.t_to);
    EXPECT_EQ(le.load.samples, load.samples);
    EXPECT_EQ(le.load.base_samples, load.base_samples);
    EXPECT_EQ(le.load.tau, load.tau);
    EXPECT_EQ(le.load.q, load.q);
    EXPECT_EQ(le.load.noise_cov, load.noise_cov);
    // kNoise, the default: the load's noise, plus the posture's bias without a baseline.
    const Eigen::MatrixXd contact_cov =
        load.has_baseline ? load.noise_cov
                          : Eigen::MatrixXd(load.noise_cov + (ev.peak_cov - 0.5 * o.covariance->gamma *
                                                                                 o.covariance->noise_intensity));
    EXPECT_EQ(le.contact_cov, contact_cov);
    const ContactInference inf = InferContact(model, load.q, load.tau, contact_cov, o.inference);
    EXPECT_EQ(le.localisation.best.segment, inf.best.segment);
    EXPECT_EQ(le.localisation.best.s, inf.best.s);
    EXPECT_EQ(le.localisation.best.force, inf.best.force);
    EXPECT_EQ(le.localisation.best.chi2, inf.best.chi2);
    EXPECT_EQ(le.localisation.ambiguous, inf.ambiguous());
    EXPECT_EQ(le.inference.flags, inf.flags);
    EXPECT_EQ(le.inference.set_width, inf.set_width);
    // The Localisation view (runner-up at least min_separation away) and its score under
    // kPredicted (the load's noise + Sigma(t_peak) - gamma W / 2).
    const Localisation L = AsLocalisation(inf, o.localisation.min_separation);
    EXPECT_EQ(le.localisation.runner_up.segment, L.runner_up.segment);
    EXPECT_EQ(le.localisation.runner_up.s, L.runner_up.s);
    EXPECT_EQ(le.localisation.runner_up.chi2, L.runner_up.chi2);
    EXPECT_EQ(le.localisation.candidates.size(), L.candidates.size());
    // The estimator's association: the load's noise + (Sigma(t_peak) - gamma W / 2).
    const Eigen::MatrixXd predicted_cov =
        load.noise_cov + (ev.peak_cov - 0.5 * o.covariance->gamma * o.covariance->noise_intensity);
    const LocalisationScore sc = localiser.Score(load.q, load.tau, L, predicted_cov);
    EXPECT_EQ(le.predicted.chi2, sc.chi2);
    EXPECT_EQ(le.predicted.dof, sc.dof);
    EXPECT_EQ(le.predicted.runner_up_chi2, sc.runner_up_chi2);
    // The history ends with the final localisation at t_end.
    ASSERT_FALSE(le.history.empty());
    EXPECT_TRUE(le.history.back().final);
    EXPECT_EQ(le.history.back().t, ev.t_end);
    EXPECT_EQ(le.history.back().s, inf.best.s);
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

// Each localised event also carries its solution scored under the predicted covariance
// (LocalisationCovariance::kPredicted: the load's noise plus the non-noise part of the
// detector's covariance at the peak, Sigma(t_peak) - gamma W / 2). With the default kNoise
// the inference weighs the load with load.noise_cov, and LocalisedEvent::predicted is
// ContactLocaliser::Score of that solution under load.noise_cov + Sigma(t_peak) - gamma W / 2
// (by hand, exact: the same operations; catches the noise covariance alone, Sigma(t_peak)
// alone, the noise part left in twice, or the peak's posture and ContactTau instead of the
// plateau's). With kPredicted the inference itself uses that covariance: Score's chi2 is the
// inference's, and its p-value chi-square(dof)'s of it.
TEST(Estimator, ScoresTheLocalisationUnderThePredictedCovariance) {
  const Model model = testing::PaperModel();
  const QuasiStaticLog log = ContactStream(model, 14.0, 12);
  EstimatorOptions o = DetectingOptions(model);
  // The calibration on this stream (the plant is the model) finds no model error and the
  // motion term vanishes at the static peak, so Sigma(t_peak) - gamma W / 2 would be zero
  // and kPredicted kNoise to rounding. A model error of 2e-6 N^2 per coordinate (the load's
  // noise is 2.5e-6 N^2, gamma W / 2 1.7-1.9e-6 N^2: measured) makes the two differ by a
  // factor ~2, so every wrong covariance below changes chi2 far beyond rounding; the
  // contact's d2 (~10^3) stays far above ON (one event either way).
  o.covariance->model_error = 2e-6 * Eigen::MatrixXd::Identity(model.nq(), model.nq());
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
  const TauCovarianceModel& m = *o.covariance;
  auto predicted_cov = [&](const LocalisedEvent& le) -> Eigen::MatrixXd {
    return le.load.noise_cov + (le.event.peak_cov - 0.5 * m.gamma * m.noise_intensity);
  };
  {
    const LocalisedEvent& le = noise->events()[0];
    ASSERT_TRUE(le.localised);
    EXPECT_EQ(le.contact_cov, le.load.noise_cov);
    const LocalisationScore sc =
        localiser.Score(le.load.q, le.load.tau, le.localisation, predicted_cov(le));
    EXPECT_EQ(le.localisation.best.segment, kSegment);
    EXPECT_EQ(le.predicted.chi2, sc.chi2);
    // Score's dof: nq - rank d(Jc^T f)/d(s, f) = 6 - 4 on segment 3 (its Jc^T has rows for
    // all 6 coordinates), not the inference's nq - 2 - 1 of the normal-force model.
    EXPECT_EQ(le.predicted.dof, model.nq() - 4);
    EXPECT_EQ(le.predicted.p_value, sc.p_value);
    EXPECT_EQ(le.predicted.ambiguous, sc.ambiguous);
    EXPECT_EQ(le.predicted.runner_up_chi2, sc.runner_up_chi2);
    // Sigma(t_peak) - gamma W / 2 is the model-error and motion terms, positive
    // semi-definite (here 2e-6 I and more), so the residual's chi2 drops from the
    // noise-only one, by about the covariances' ratio (2.5e-6 / 4.5e-6): at least 20 %.
    EXPECT_LT(le.predicted.chi2, 0.8 * le.localisation.best.chi2);
    EXPECT_GT(le.predicted.chi2, 0.0);
  }
  const LocalisedEvent& lp = predicted->events()[0];
  ASSERT_TRUE(lp.localised);
  EXPECT_EQ(lp.contact_cov, predicted_cov(lp));
  // The same statistic by two routes: the inference's whitened least-squares residual
  // (a solve with the covariance's Cholesky factor L) and Score's recomputed one (L^-1
  // formed explicitly, the force at the point again): equal to rounding, measured 1e-15 to
  // 3e-15 relative (chi2, runner-up) on this stream; 1e-9 relative is rounding with a
  // wide margin, while another covariance (the noise alone: +80 % here) or point moves it
  // by far more.
  EXPECT_NEAR(lp.predicted.chi2, lp.localisation.best.chi2, 1e-9 * lp.localisation.best.chi2);
  EXPECT_EQ(lp.predicted.dof, model.nq() - 4);
  EXPECT_EQ(lp.predicted.p_value, ChiSquareSurvival(lp.predicted.chi2, lp.predicted.dof));
  // The runner-up: the localisation's (the best segment cell at least min_separation away,
  // by its grid chi2) re-scored under the same covariance: the same to rounding.
  ASSERT_GE(lp.localisation.runner_up.segment, 0);
  EXPECT_EQ(lp.predicted.runner_up_segment, lp.localisation.runner_up.segment);
  EXPECT_NEAR(lp.predicted.runner_up_chi2, lp.localisation.runner_up.chi2,
              1e-9 * lp.localisation.runner_up.chi2);
  EXPECT_EQ(lp.predicted.ambiguous,
            lp.predicted.runner_up_chi2 - lp.predicted.chi2 < o.localisation.ambiguity_chi2);
  // The localisation's own ambiguity is the inference's (credible-set flags), not Score's
  // runner-up test: here they differ (the set under the wider covariance is flagged, the
  // runner-up is 83 chi2 away), which catches Localisation::ambiguous taken from Score.
  EXPECT_EQ(lp.localisation.ambiguous, lp.inference.ambiguous());
  EXPECT_TRUE(lp.localisation.ambiguous);
  EXPECT_FALSE(lp.predicted.ambiguous);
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
