// Issue 8's claims: contact detection with a calibrated false-alarm rate, the covariance of
// tau_hat checked by its NEES, and contact localisation along the body, all on the digital
// twin of the paper's arm (problems/twin.h) with the learned observer of the twin claims
// (estimation/twin_training.h: eq. 14, gamma = 0.5 1/s, GP of Psi_hat on u trained by
// Algorithm 1 on the paper's protocol).
//
// Data, all contact-free except the pole and constant-force runs, each a separate twin
// simulation with its own mocap-noise seed:
//  - training: the paper's 9 training holds (Algorithm 1 -> the GP);
//  - calibration: holds with random chamber pressures (seed 1001): the covariance model
//    (estimate_covariance.h) is estimated here and nowhere else;
//  - evaluation: other random-pressure hold programs (seeds 2001..): false-alarm rate and
//    contact-free NEES;
//  - constant forces: a known constant point load on the truth body at the middle of
//    segment 1, 2 or 3, over random-pressure holds: NEES of tau_hat - Jc^T f;
//  - pole: the paper's experiment 2 (twin_scenarios.h): detection delay, localisation,
//    on the evaluation pole sets 200 + 10 seed + k (k = 0, 1, 2; 210, 211, 212 for seed 1;
//    one set in --quick). Until issue 18 the evaluated sets were 0, 1, 2; the junction rule
//    of the start-value localiser used until the contact inference and the detector's baseline fix (contact_detector.h) were designed after looking
//    at their misses, so 0, 1, 2 are a tuning set now and are never scored here;
//  - localisation calibration: another pole set (set 100 + seed; its first 6 pushes in
//    --quick) with known contact points: the contact inference's relative model error kappa
//    (contact_inference.h), never one of the evaluated pole sets.
// The pole pushes are scored from the detector's own events by the evaluation protocol's
// EvaluateEvents (estimation/evaluation.h, as the held-out group scores softdob_estimate):
// each event is localised as softdob_estimate localises it (its settled contact load and
// the contact inference on it) and converted to the events.csv fields; a push is detected when an event starts in its true contact interval
// (t_on - 0.2 s <= t_start <= t_off, one event per push), masked (not detected) when only
// an earlier event covers its onset; the force ratio is ||f localised|| / ||f_true||, f_true
// the truth's mean over the event's plateau. The truth matches and scores only: no true onset, release or
// segment chooses a sample, a segment or a window.
// Data in DIR/detect/*.csv.

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "benchmarks/reproduce/claim_util.h"
#include "benchmarks/reproduce/claims.h"
#include "benchmarks/reproduce/pole_contacts.h"
#include "estimation/contact_detector.h"
#include "estimation/contact_inference.h"
#include "estimation/contact_load.h"
#include "estimation/estimate_covariance.h"
#include "estimation/estimator.h"
#include "estimation/evaluation.h"
#include "estimation/localisation.h"
#include "estimation/twin_scenarios.h"
#include "estimation/internal/estimate_report.h"
#include "estimation/internal/twin_training.h"
#include "problems/csv_table.h"
#include "problems/kinematics.h"
#include "problems/twin.h"

namespace softdob::reproduce {
namespace {

constexpr double kAlpha = 0.01;          // nominal false-alarm rate
constexpr double kNeesSpacing = 10.0;    // [s] = 5 / gamma: NEES samples ~independent
constexpr double kWindow = 10.0;         // [s] decision windows for the event rate

// A random-pressure hold program (the held-out protocol with another seed and hold time).
HoldProgram RandomHolds(const TwinProtocolOptions& base, uint64_t seed, int holds,
                        double hold_time) {
  TwinProtocolOptions o = base;
  o.held_out_seed = seed;
  o.held_out_holds = holds;
  o.hold_time = hold_time;
  return HeldOutProgram(o);
}

// The observer, its predicted covariance and the detector over one log.
struct Processed {
  EstimateLog est;
  Eigen::MatrixXd gp_var;             // N x nq
  std::vector<Eigen::MatrixXd> cov;   // N, nq x nq (empty before calibration)
  std::vector<double> d2;             // N
  std::vector<int> above, in_contact; // N
  std::vector<ContactEvent> events;
};

Processed RunEstimator(const Model& nominal, const std::shared_ptr<learning::MultiOutputGp>& gp,
                       const TwinLog& log, const TauCovarianceModel* cov_model) {
  std::shared_ptr<GpCorrection> corr;
  auto obs = MakeTwinObserver(nominal, gp, &corr);
  Processed p;
  p.est = RunObserver(obs.get(), log.t, log.q, log.u);
  const Eigen::Index N = log.t.size();
  const int nq = nominal.nq();
  p.gp_var.setZero(N, nq);
  Eigen::VectorXd mean, var;
  for (Eigen::Index k = 0; k < N; ++k) {
    corr->CalcWithVariance(log.q.row(k).transpose(), log.u.row(k).transpose(), &mean, &var);
    p.gp_var.row(k) = var.transpose();
  }
  if (!cov_model) return p;
  // The per-sample threshold test these claims are about (contact_detector.h; the change
  // test, softdob_estimate's default, is scored by the heldout group).
  ContactDetector det(nq, [] {
    DetectorOptions o;
    o.method = DetectionMethod::kThreshold;
    o.false_alarm_rate = kAlpha;
    return o;
  }());
  p.cov.resize(N);
  p.d2.resize(N);
  p.above.resize(N);
  p.in_contact.resize(N);
  for (Eigen::Index k = 0; k < N; ++k) {
    CalcTauCovariance(*cov_model, p.est.gamma[k], p.gp_var.row(k).transpose(), &p.cov[k]);
    const DetectorSample s = det.Update(log.t[k], log.q.row(k).transpose(),
                                        p.est.tau_hat.row(k).transpose(), p.cov[k],
                                        p.est.gamma[k]);
    p.d2[k] = s.statistic;
    p.above[k] = s.above_on;
    p.in_contact[k] = s.in_contact;
  }
  det.Finish();
  p.events = det.events();
  return p;
}

// NEES samples every kNeesSpacing s from t0 on: e_k^T Sigma_k^-1 e_k.
void CollectNees(const Processed& p, const Eigen::VectorXd& t, const Eigen::MatrixXd& error,
                 double t0, std::vector<double>* spaced, std::vector<double>* all) {
  double next = t0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (t[k] < t0) continue;
    const double n = CalcNees(error.row(k).transpose(), p.cov[k]);
    all->push_back(n);
    if (t[k] >= next - 1e-9) {
      spaced->push_back(n);
      next += kNeesSpacing;
    }
  }
}

// Every event of the detector localised as softdob_estimate localises it when it ends
// (estimator.h): its contact load (contact_load.h: the observer inverted, averaged over the
// event's plateau, against its pre-contact baseline, from the samples up to the event's end;
// no truth is read) and the contact inference on it (contact_inference.h) with the load's
// noise covariance; without inference options, not localised.
std::vector<LocalisedEvent> LocaliseEvents(const Model& model, const TwinLog& log, const Processed& p,
                                           const ContactInferenceOptions* inference,
                                           const TauCovarianceModel& cm) {
  std::vector<LocalisedEvent> out;
  ContactLoadTracker tracker(model.nq(), ContactLoadOptions{});
  Eigen::Index k = 0;
  for (size_t i = 0; i < p.events.size(); ++i) {
    LocalisedEvent le;
    le.event = p.events[i];
    if (inference) {
      for (; k < log.t.size() && log.t[k] <= le.event.t_end + 1e-12; ++k) {
        tracker.Push(log.t[k], log.q.row(k).transpose(), p.est.tau_hat.row(k).transpose(), p.est.gamma[k]);
      }
      const double not_before = i > 0 ? p.events[i - 1].t_end : -std::numeric_limits<double>::infinity();
      le.load = tracker.Load(le.event.t_start, le.event.t_peak, not_before, cm.noise_intensity,
                             i > 0 ? p.events[i - 1].t_peak : std::numeric_limits<double>::quiet_NaN());
      le.contact_cov = le.load.noise_cov;
      le.inference = InferContact(model, le.load.q, le.load.tau, le.contact_cov, *inference);
      le.localisation = AsLocalisation(le.inference, LocalisationOptions{}.min_separation);
      le.localised = true;
    }
    out.push_back(le);
  }
  return out;
}

// One pole set through the evaluation protocol: its pushes as true contacts, the detector's
// localised events as events.csv would hold them (ScoredEventsOf), scored by EvaluateEvents
// (events start in a contact when t_on - 0.2 s <= t_start <= t_off, one event per contact;
// a contact covered only by an earlier event is masked, not detected; force ratio and
// direction against the truth averaged over the event's plateau). The truth matches and scores only.
struct ScoredSet {
  std::vector<TrueContact> contacts;
  std::vector<int> push_of;  // contact -> push
  std::vector<LocalisedEvent> events;
  Evaluation eval;
};
ScoredSet ScoreSet(const Model& model, const TwinLog& log, const PoleExperiment& exp,
                   const Processed& p, const ContactInferenceOptions* inference,
                   const TauCovarianceModel& cm) {
  ScoredSet s;
  s.contacts = PushContacts(log, exp.events, &s.push_of);
  s.events = LocaliseEvents(model, log, p, inference, cm);
  s.eval = EvaluateEvents(s.contacts, ScoredEventsOf(s.events, inference != nullptr), log.t,
                          log.f_ext);
  return s;
}

// The pole experiments' data for the detection-delay and localisation claims.
struct PoleData {
  const Model* nominal;
  std::shared_ptr<learning::MultiOutputGp> gp;
  const TauCovarianceModel* cm;
  std::vector<const TwinLog*> logs;        // the evaluation pole sets
  std::vector<const PoleExperiment*> sets;
  std::vector<int> set_seeds;
  const TwinLog* calib_log;                // the localisation calibration set
  const PoleExperiment* calib;
  int calib_seed;
  std::filesystem::path data;              // DIR/detect
};

// The contact inference's model error kappa (contact_inference.h) from the calibration pole
// set only: each push detected by the protocol's rule, that event's contact load as the
// evaluation localises it, the known point the middle of the pushed segment.
ContactModelErrorCalibration CalibrateKappa(const PoleData& d, const ContactInferenceOptions& inference) {
  const Processed p = RunEstimator(*d.nominal, d.gp, *d.calib_log, d.cm);
  const ScoredSet set = ScoreSet(*d.nominal, *d.calib_log, *d.calib, p, &inference, *d.cm);
  std::vector<KnownContact> known;
  for (const EventMatch& m : set.eval.matches) {
    if (m.status != MatchStatus::kDetected) continue;
    const LocalisedEvent& le = set.events[m.event];
    known.push_back({le.load.q, le.load.tau, le.contact_cov, set.contacts[m.contact].segment - 1, 0.5});
  }
  return CalibrateContactModelError(*d.nominal, known, inference);
}

// The tallies of the pole evaluation (pushes that never touched: untouched; every other
// push is a true contact of the protocol).
struct PoleScores {
  Evaluation total;  // EvaluateEvents over the sets (Accumulate)
  std::vector<double> force_ratio, force_ratio_all, arc_err_unamb;
  int pushes = 0, untouched = 0, right_by_seg[3] = {0, 0, 0}, n_by_seg[3] = {0, 0, 0};
};

// DIR/detect/pole_localisation.csv's columns (status: 0 detected, 1 masked, 2 missed; the
// event's columns NaN unless detected).
std::vector<std::string> PoleColumns() {
  return {"set", "push", "segment", "t_onset", "t_release", "status", "event", "t_detect",
          "delay", "t_peak", "seg_hat", "s_hat", "f_hat0", "f_hat1", "f_hat2", "chi2",
          "residual_N", "ambiguous", "f_true0", "f_true1", "f_true2", "force_ratio",
          "direction_cosine"};
}

// Per push rows of DIR/detect/pole_localisation.csv, and the per-segment and unambiguous
// tallies of one scored set.
void TallySet(int set, const ScoredSet& ss, const TwinLog& log, const PoleExperiment& exp,
              PoleScores* s, std::vector<std::vector<double>>* rows) {
  const double nan = std::nan("");
  for (const PoleEvent& push : exp.events) ++s->n_by_seg[push.segment - 1];
  s->pushes += static_cast<int>(exp.events.size());
  s->untouched += static_cast<int>(exp.events.size() - ss.contacts.size());
  for (size_t c = 0; c < ss.contacts.size(); ++c) {
    const EventMatch& m = ss.eval.matches[c];
    const int seg = ss.contacts[c].segment - 1;
    std::vector<double> row = {double(set), double(ss.push_of[c]), double(seg + 1),
                               ss.contacts[c].t_on, exp.events[ss.push_of[c]].t_release,
                               double(static_cast<int>(m.status))};
    if (m.status != MatchStatus::kDetected) {  // not localised, counted as a wrong segment
      row.resize(PoleColumns().size(), nan);
      rows->push_back(row);
      continue;
    }
    const LocalisedEvent& le = ss.events[m.event];
    const Localisation& L = le.localisation;
    s->right_by_seg[seg] += m.segment_hit;
    if (!L.ambiguous) s->arc_err_unamb.push_back(m.arc_error);
    if (m.force_scored) {
      s->force_ratio_all.push_back(m.force_ratio);
      if (!L.ambiguous) s->force_ratio.push_back(m.force_ratio);
    }
    Eigen::Vector3d f_true = Eigen::Vector3d::Zero();  // the truth's mean over the plateau
    int n = 0;
    for (Eigen::Index k = 0; k < log.t.size(); ++k) {
      if (log.t[k] < le.load.t_from || log.t[k] > le.load.t_to) continue;
      f_true += log.f_ext.row(k).transpose();
      ++n;
    }
    if (n > 0) f_true /= n;
    for (double v : {double(m.event), le.event.t_detect, m.delay, le.event.t_peak,
                     double(L.best.segment + 1), L.best.s, L.best.force.x(), L.best.force.y(),
                     L.best.force.z(), L.best.chi2, L.best.residual_norm, double(L.ambiguous),
                     f_true.x(), f_true.y(), f_true.z(), m.force_scored ? m.force_ratio : nan,
                     m.force_scored ? m.direction_cosine : nan}) {
      row.push_back(v);
    }
    rows->push_back(row);
  }
}

// Every evaluation set scored by the protocol (ScoreSet); per push rows into
// DIR/detect/pole_localisation.csv (status 0 detected, 1 masked, 2 missed).
PoleScores ScorePoles(const PoleData& d, const ContactInferenceOptions& inference) {
  PoleScores s;
  std::vector<std::vector<double>> rows;
  for (size_t set = 0; set < d.sets.size(); ++set) {
    const TwinLog& log = *d.logs[set];
    const Processed p = RunEstimator(*d.nominal, d.gp, log, d.cm);
    const ScoredSet ss = ScoreSet(*d.nominal, log, *d.sets[set], p, &inference, *d.cm);
    TallySet(static_cast<int>(set), ss, log, *d.sets[set], &s, &rows);
    Accumulate(ss.eval, &s.total);
  }
  const std::vector<std::string> cols = PoleColumns();
  Eigen::MatrixXd M(rows.size(), cols.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < cols.size(); ++c) M(r, c) = rows[r][c];
  }
  WriteCsv((d.data / "pole_localisation.csv").string(), cols, M);
  return s;
}

// detect.delay_s, detect.pole_detection_rate, detect.pole_masked_contacts.
void AppendDetectionClaims(const PoleScores& s, const std::string& pole_note,
                           std::vector<Claim>* claims) {
  const Evaluation& e = s.total;
  const std::string counts =
      std::to_string(e.detected) + "/" + std::to_string(s.pushes) + " pushes detected, " +
      std::to_string(e.masked) + " masked (covered only by an event that began before t_on - "
      "0.2 s: the observer's output of an earlier push still decaying), " +
      std::to_string(e.contacts - e.detected - e.masked) + " missed, " +
      std::to_string(s.untouched) + " never touched; " + std::to_string(e.false_events) +
      " false events (overlapping no contact's window), " + std::to_string(e.extra_events) +
      " extra (a second event in a contact). ";
  claims->push_back({"detect.delay_s", "(the paper detects by eye)", Median(e.delays), "s",
                     "Median of t_detect - true onset over the " + std::to_string(e.delays.size()) +
                         " detected pushes. " + counts + pole_note});
  claims->push_back({"detect.pole_detection_rate", "100 %",
                     s.pushes ? double(e.detected) / s.pushes : 0.0, "1",
                     "Detected pushes / pushes by EvaluateEvents' rule (evaluation.h, the "
                     "held-out protocol's): an event starts in a push when t_on - 0.2 s <= "
                     "t_start <= t_off, one event per push; a masked push is not detected. " +
                         counts + pole_note});
  claims->push_back({"detect.pole_masked_contacts", "(not in the paper)", double(e.masked), "1",
                     "Pushes with no event starting in them whose onset an earlier event "
                     "still covers (EvaluateEvents' kMasked): counted as not detected in "
                     "detect.pole_detection_rate. " + counts + pole_note});
}

// The localisation note shared by the localise.* claims.
std::string LocalisationNote(const PoleData& d, const ContactModelErrorCalibration& rel,
                             const PoleScores& s, const std::string& eval_sets) {
  auto seg = [&](int i) { return std::to_string(s.right_by_seg[i]) + "/" + std::to_string(s.n_by_seg[i]); };
  return "Per detected push: its event localised as softdob_estimate localises it when it ends "
         "(estimator.h; no time chosen from the truth): the contact load (contact_load.h: the "
         "observer inverted, l = (tau_hat_k - a tau_hat_{k-1}) / (1 - a), averaged over the "
         "event's plateau [t_start + 0.5 D, t_start + 0.9 D], D = t_peak - t_start, minus its "
         "mean over 2 / gamma before the event) and the contact inference on it (contact_inference.h: the posterior "
         "over 40 cells per segment, the force normal to the backbone with a friction prior of "
         "0.3, the 90 % credible set, flagged ambiguous when the set touches several segments, is "
         "wider than 0.25 segment lengths or its forces differ by more than 1.5x), weighed with "
         "the load's noise covariance inflated by the relative model error kappa = " +
         Fmt(rel.kappa) + ". kappa is calibrated ONLY on a separate pole set (set " +
         std::to_string(d.calib_seed) + ", mocap noise seed " + std::to_string(100 + d.calib_seed) +
         "; the evaluation sets are " + eval_sets + "): mean chi2 at the known point (middle of "
         "the pushed segment) of its " + std::to_string(rel.contacts) + " detected pushes " +
         Fmt(rel.mean_chi2) + " over its dof " + std::to_string(rel.dof) +
         ". A push not detected (missed or masked) counts as a wrong segment. Right segment by "
         "segment: " + seg(0) + ", " + seg(1) + ", " + seg(2) + "; " +
         std::to_string(s.total.ambiguous) + " flagged ambiguous; true point in the credible set " +
         std::to_string(s.total.covered) + "/" + std::to_string(s.total.set_scored) +
         ". Per push: DIR/detect/pole_localisation.csv (status 0 detected, 1 masked, 2 missed).";
}

// localise.segment_accuracy, localise.arc_error, localise.force_ratio.
void AppendLocalisationClaims(const std::string& loc_note, const PoleScores& s,
                              std::vector<Claim>* claims) {
  const Evaluation& e = s.total;
  claims->push_back({"localise.segment_accuracy", "(not in the paper)",
                     s.pushes ? double(e.segment_hits) / s.pushes : 0.0, "1",
                     std::to_string(e.segment_hits) + "/" + std::to_string(s.pushes) +
                         " pushes. " + loc_note});
  claims->push_back(
      {"localise.arc_error", "(not in the paper)", Median(e.arc_errors), "segment lengths",
       "Median |(i_hat + s_hat) - (i + 0.5)| over the " + std::to_string(e.arc_errors.size()) +
       " localised detected pushes (segment lengths along the body). Over the " +
       std::to_string(s.arc_err_unamb.size()) + " not flagged ambiguous: " +
       (s.arc_err_unamb.empty() ? std::string("none") : Fmt(Median(s.arc_err_unamb))) +
       ". On segment 1, with 3 coordinates (dx, dy, dL), a normal force (2 components) plus s "
       "meets 3 equations: s is barely determined there, and the set spreads along the segment "
       "(flagged ambiguous). " + loc_note});
  claims->push_back(
      {"localise.force_ratio", "(not in the paper)", Median(s.force_ratio_all), "1",
       "Median over the " + std::to_string(s.force_ratio_all.size()) + " of " +
       std::to_string(s.total.localised) + " localised detected pushes with true ||f|| >= 0.05 N "
       "of ||f_hat|| / ||f_true||, f_true the truth's mean over the event's plateau "
       "(EvaluateEvents' force ratio), ambiguous ones included: an ambiguous event reports the "
       "force at its posterior's median point (contact_inference.h). Over the " +
       std::to_string(s.force_ratio.size()) + " not flagged ambiguous: " +
       (s.force_ratio.empty() ? std::string("none") : Fmt(Median(s.force_ratio))) + ". " + loc_note});
}

// detect.delay_s, detect.pole_*, localise.*: the pole sets scored by the protocol.
void AppendPoleClaims(const PoleData& d, std::vector<Claim>* claims) {
  // The calibration set must be none of the evaluation sets (its chamber pair and push
  // order come from its set seed, its mocap noise from 100 + that seed).
  for (int s : d.set_seeds) {
    CHECK_NE(s, d.calib_seed) << "calibration pole set is evaluated";
    CHECK(s > 2) << "pole sets 0, 1, 2 are the detector's tuning sets (top of this file)";
  }
  ContactInferenceOptions inference;  // softdob_estimate's defaults
  const ContactModelErrorCalibration rel = CalibrateKappa(d, inference);
  inference.model_error = rel.kappa;
  const PoleScores s = ScorePoles(d, inference);
  const int nq = d.nominal->nq();
  std::string eval_sets;
  for (int seed : d.set_seeds) eval_sets += (eval_sets.empty() ? "" : ", ") + std::to_string(seed);
  const std::string pole_note =
      std::to_string(d.sets.size()) + " pole set(s) (sets " + eval_sets + ") x 12 pushes "
      "(twin_scenarios.h: segments 1..3, (+x, +-y), 2 s holds, 3.5 s gaps, the first while the "
      "observer still converges), scored from the detector's own events by EvaluateEvents "
      "(evaluation.h); a push's true contact is its samples with true ||f_ext|| > 0.01 N; the "
      "truth matches and scores only. Detector: alpha = 1 % (ON chi2_0.99(9) = " +
      Fmt(ChiSquareQuantile(1 - kAlpha, nq)) + "), OFF at the chi2(9) median, 0.2 s minimum "
      "duration, 0.5 s below OFF to end.";
  AppendDetectionClaims(s, pole_note, claims);
  AppendLocalisationClaims(LocalisationNote(d, rel, s, eval_sets), s, claims);
}

// A known constant point load of a constant_force run.
struct ForceCase {
  int segment;  // 1..3
  Eigen::Vector3d f;
};

// The detection experiments (see the top of this file) and their simulated logs: runs are
// training, calibration, the contact-free evaluation runs, the constant-force runs, the
// evaluation pole sets and the localisation calibration set, in that order.
struct DetectRuns {
  // Sizes: quick / full.
  int calib_holds = 0;
  double calib_hold_time = 24.0;  // [s] long holds: the noise term's windows (5/gamma settling + 14 s)
  int eval_runs = 0, eval_holds = 0, pole_sets = 0;
  int force_runs = 0;  // segments 1..3, (twice in full)
  double force_hold_time = 16.0;
  int force_holds = 2;
  uint64_t s0 = 0;  // the run's seed
  std::vector<ForceCase> force_cases;
  std::vector<PoleExperiment> poles;
  int loc_calib_set = 0;
  PoleExperiment loc_calib;
  std::vector<TwinRun> runs;
  std::vector<TwinLog> logs;  // one per run
  int i_calib() const { return 1; }
  int i_eval() const { return 2; }
  int i_force() const { return i_eval() + eval_runs; }
  int i_pole() const { return i_force() + force_runs; }
  int i_loc_calib() const { return i_pole() + pole_sets; }
  // The evaluated pole sets (see the top of this file; never 0, 1, 2, the tuning sets).
  int pole_set_seed(int k) const { return 200 + 10 * static_cast<int>(s0) + k; }
};

// Constant known forces: 0.3 N horizontal at the middle of physical segment k (truth
// sub-segment N/2 of it, s = 0), on from t = 0, over random-pressure holds.
void AddConstantForceRuns(const Twin& twin, const TwinProtocolOptions& po, DetectRuns* d) {
  const int N_sub = twin.options.subsegments;
  for (int r = 0; r < d->force_runs; ++r) {
    const int seg = 1 + r % 3;
    const double ang = 0.5 + 1.7 * r;  // direction in the horizontal plane
    const Eigen::Vector3d f = 0.3 * Eigen::Vector3d(std::cos(ang), std::sin(ang), 0.0);
    d->force_cases.push_back({seg, f});
    TwinRun run = MakeHoldRun("constant_force_" + std::to_string(r),
                              RandomHolds(po, 3000 + d->s0 + r, d->force_holds, d->force_hold_time),
                              po, 40 + r);
    PointLoad load;
    load.segment = (seg - 1) * N_sub + N_sub / 2;
    load.s = N_sub % 2 == 0 ? 0.0 : 0.5;
    load.force = [f](double) { return f; };
    run.point_loads.push_back(load);
    d->runs.push_back(run);
  }
}

// The pole sets: the evaluated ones, then a separate set with known contact points (another
// chamber pair and push order) that calibrates the contact inference's model error kappa
// (contact_inference.h), never evaluated.
void AddPoleRuns(const Twin& twin, const TwinProtocolOptions& po, bool quick, DetectRuns* d) {
  for (int s = 0; s < d->pole_sets; ++s) {
    d->poles.push_back(MakePoleExperiment(twin, po, d->pole_set_seed(s)));
    d->runs.push_back(d->poles.back().run);
  }
  d->loc_calib_set = 100 + static_cast<int>(d->s0);
  d->loc_calib = MakePoleExperiment(twin, po, d->loc_calib_set);
  PoleExperiment& loc_calib = d->loc_calib;
  if (quick) {  // its first 6 pushes
    loc_calib.events.resize(std::min<size_t>(6, loc_calib.events.size()));
    const double t_stop = loc_calib.events.back().t_end + 1.0;
    loc_calib.run.options.duration = t_stop;
    std::erase_if(loc_calib.run.breakpoints, [t_stop](double b) { return b >= t_stop; });
  }
  d->runs.push_back(loc_calib.run);
  d->runs.back().name = "localisation_calibration";
}

DetectRuns MakeDetectRuns(const Twin& twin, const TwinProtocolOptions& po, const Context& ctx) {
  DetectRuns d;
  d.s0 = ctx.seed;
  d.calib_holds = ctx.quick ? 5 : 20;
  d.eval_runs = ctx.quick ? 1 : 3;
  d.eval_holds = ctx.quick ? 6 : 10;
  d.pole_sets = ctx.quick ? 1 : 3;
  d.force_runs = ctx.quick ? 3 : 6;
  d.runs.push_back(MakeHoldRun("training", TrainingProgram(po), po, 1));
  d.runs.push_back(MakeHoldRun("calibration", RandomHolds(po, 1000 + d.s0, d.calib_holds, d.calib_hold_time), po, 3));
  for (int r = 0; r < d.eval_runs; ++r) {
    d.runs.push_back(MakeHoldRun("contact_free_" + std::to_string(r),
                                 RandomHolds(po, 2000 + d.s0 + r, d.eval_holds, po.hold_time), po, 20 + r));
  }
  AddConstantForceRuns(twin, po, &d);
  AddPoleRuns(twin, po, ctx.quick, &d);
  return d;
}

// All runs in parallel. False (with a detect.simulation_failed claim) when a run failed.
bool SimulateDetectRuns(const Twin& twin, int threads, DetectRuns* d, std::vector<Claim>* claims) {
  d->logs.assign(d->runs.size(), TwinLog());
  ParallelFor(static_cast<int>(d->runs.size()), threads,
              [&](int i) { d->logs[i] = SimulateTwin(twin, d->runs[i]); });
  for (size_t i = 0; i < d->logs.size(); ++i) {
    if (!d->logs[i].ok) {
      claims->push_back({"detect.simulation_failed", "", 1.0, "1", d->runs[i].name + ": " + d->logs[i].error});
      return false;
    }
  }
  return true;
}

std::string CalibrationNote(const DetectRuns& d, const CovarianceCalibration& cal) {
  const TauCovarianceModel& cm = cal.model;
  return "Covariance (estimate_covariance.h) from the calibration run only (" +
      std::to_string(d.calib_holds) + " random-pressure holds of " + Fmt(d.calib_hold_time) +
      " s, seed " + std::to_string(1000 + d.s0) + "): trace of gamma W/2 " + Fmt(cal.noise_cov.trace()) +
      " N^2 (Theorem 3 term, " + std::to_string(cal.windows) + " hold windows), mean GP variance " +
      Fmt(cal.mean_gp_cov.trace()) + " N^2 scaled by kappa = " + Fmt(cm.gp_variance_scale) + " (by the calibration samples' tail: "
      "exceedance rates of the chi2(9) 90/95/99 % quantiles nearest 10/5/1 %, mismatch sum "
      "log^2(rate/p) " + Fmt(cal.tail_mismatch) + "), model error " + Fmt(cm.model_error.trace()) +
      " N^2 (clipped " + Fmt(cal.clipped_trace) + "), second moment " + Fmt(cal.second_moment.trace()) + " N^2.";
}

// The tallies of the contact-free evaluation runs.
struct ContactFreeTally {
  int64_t samples = 0, above = 0, in_contact = 0, events = 0, windows = 0, windows_flagged = 0;
  double duration = 0.0;
  std::vector<double> nees, nees_all;  // spaced kNeesSpacing apart; every sample
};

// The detector over the contact-free evaluation runs: false alarms, events, decision
// windows and NEES; each run's statistic into DIR/detect/NAME_statistic.csv.
ContactFreeTally EvaluateContactFreeRuns(const Model& nominal,
                                         const std::shared_ptr<learning::MultiOutputGp>& gp,
                                         const TauCovarianceModel& cm, const DetectRuns& d,
                                         const std::filesystem::path& data) {
  ContactFreeTally c;
  for (int r = 0; r < d.eval_runs; ++r) {
    const TwinLog& log = d.logs[d.i_eval() + r];
    const Processed p = RunEstimator(nominal, gp, log, &cm);
    for (size_t k = 0; k < p.d2.size(); ++k) {
      ++c.samples;
      c.above += p.above[k];
      c.in_contact += p.in_contact[k];
    }
    c.events += p.events.size();
    c.duration += log.t[log.t.size() - 1] - log.t[0];
    for (double w = log.t[0]; w + kWindow <= log.t[log.t.size() - 1] + 1e-9; w += kWindow) {
      ++c.windows;
      bool hit = false;
      for (const ContactEvent& e : p.events) hit = hit || (e.t_detect >= w && e.t_detect < w + kWindow);
      c.windows_flagged += hit;
    }
    CollectNees(p, log.t, p.est.tau_hat, log.t[0] + 5.0 / kTwinGamma, &c.nees, &c.nees_all);
    Eigen::MatrixXd out(log.t.size(), 4);
    out.col(0) = log.t;
    out.col(1) = Eigen::Map<const Eigen::VectorXd>(p.d2.data(), p.d2.size());
    for (size_t k = 0; k < p.d2.size(); ++k) {
      out(k, 2) = p.above[k];
      out(k, 3) = p.in_contact[k];
    }
    WriteCsv((data / (d.runs[d.i_eval() + r].name + "_statistic.csv")).string(),
             {"t", "statistic", "above_on", "in_contact"}, out);
  }
  return c;
}

// detect.false_alarm_rate, detect.false_events_per_min, detect.nees_mean.contact_free.
void AppendContactFreeClaims(const ContactFreeTally& c, const DetectRuns& d,
                             const TwinProtocolOptions& po, int nq, const std::string& cal_note,
                             std::vector<Claim>* claims) {
  const int64_t samples = c.samples, events = c.events;
  const double duration = c.duration;
  const double rate = samples ? double(c.above) / samples : std::nan("");
  const std::string eval_note =
      std::to_string(d.eval_runs) + " contact-free twin run(s) of " + std::to_string(d.eval_holds) +
      " random-pressure holds (" + Fmt(po.hold_time) + " s each, ramps included), " +
      Fmt(duration) + " s, " + std::to_string(samples) + " samples at 100 Hz, seeds " +
      std::to_string(2000 + d.s0) + "..";
  claims->push_back(
      {"detect.false_alarm_rate", "(not in the paper; near the nominal 1 %)", rate, "1",
       "DEFINITION: the fraction of contact-free samples whose statistic d2 = tau_hat^T Sigma^-1 "
       "tau_hat exceeds the ON threshold chi2_{0.99}(9) = " + Fmt(ChiSquareQuantile(1 - kAlpha, nq)) +
       ", i.e. the per-sample (marginal) false-alarm probability the chi-square quantile "
       "calibrates; nominal 1 %. It is NOT the rate of declared contacts: tau_hat is low-pass "
       "filtered (correlation time 1/gamma = 2 s), exceedances come in runs, and the minimum "
       "duration (0.2 s) and hysteresis (OFF at the chi2 median) act on those runs. Measured on "
       "the same data: " + std::to_string(events) + " declared false contact events (" +
       Fmt(events / (duration / 60.0)) + " per minute), " + Fmt(double(c.in_contact) / samples) +
       " of samples inside a declared event, " + std::to_string(c.windows_flagged) + "/" +
       std::to_string(c.windows) + " decision windows of " + Fmt(kWindow) +
       " s with a declared event. " + eval_note + ". " + cal_note});
  claims->push_back({"detect.false_events_per_min", "(not in the paper)",
                     events / (duration / 60.0), "1/min",
                     "Declared contact events (hysteresis + minimum duration) per minute on the "
                     "contact-free evaluation runs; measured, not set by alpha (see "
                     "detect.false_alarm_rate). " + eval_note + "."});
  const std::vector<double>& nees_free = c.nees;
  double lo, hi;
  ChiSquareMeanBand(nq, static_cast<int>(nees_free.size()), 0.05, &lo, &hi);
  claims->push_back(
      {"detect.nees_mean.contact_free", "(not in the paper; inside the chi-square 95 % band)",
       Mean(nees_free), "1",
       "Mean NEES of tau_hat (true tau_ext = 0) over " + std::to_string(nees_free.size()) +
           " samples spaced " + Fmt(kNeesSpacing) + " s = 5/gamma apart (correlation e^-5: "
           "~independent), from 10 s on. 95 % band for the mean of " +
           std::to_string(nees_free.size()) + " independent chi2(9) values: [" + Fmt(lo) +
           ", " + Fmt(hi) + "] (chi2(" + std::to_string(nq * nees_free.size()) + ") / " +
           std::to_string(nees_free.size()) + "); " + (Mean(nees_free) >= lo && Mean(nees_free) <= hi ? "inside" : "OUTSIDE") +
           ". Mean over all " + std::to_string(c.nees_all.size()) + " samples: " +
           Fmt(Mean(c.nees_all)) + ". " + eval_note + "."});
}

// NEES of tau_hat - Jc(q)^T f over the constant-force runs (nominal Jacobian at (segment,
// 0.5)), after each hold's ramp and 5/gamma of settling: spaced samples and every sample.
void CollectConstantForceNees(const Model& nominal,
                              const std::shared_ptr<learning::MultiOutputGp>& gp,
                              const TauCovarianceModel& cm, const DetectRuns& d,
                              std::vector<double>* spaced, std::vector<double>* all) {
  Kinematics kin;
  Eigen::Matrix3Xd jv;
  for (int r = 0; r < d.force_runs; ++r) {
    const TwinLog& log = d.logs[d.i_force() + r];
    const Processed p = RunEstimator(nominal, gp, log, &cm);
    Eigen::MatrixXd err = p.est.tau_hat;
    for (Eigen::Index k = 0; k < log.t.size(); ++k) {
      const Eigen::VectorXd q = log.q.row(k).transpose();
      CalcKinematics(nominal, q, &kin);
      CalcBodyPoint(nominal, q, kin, d.force_cases[r].segment - 1, 0.5, &jv);
      err.row(k) -= (jv.transpose() * d.force_cases[r].f).transpose();
    }
    // After each hold's ramp, 5/gamma of settling (tau_ext steps in at t = 0).
    for (int h = 0; h < d.force_holds; ++h) {
      const double t0 = h * d.force_hold_time + 5.0 / kTwinGamma;
      std::vector<double> s_h, a_h;
      CollectNees(p, log.t, err, t0, &s_h, &a_h);
      const Eigen::Index k_end = RowAt(log.t, (h + 1) * d.force_hold_time);
      for (size_t i = 0; i < s_h.size(); ++i) {
        if (t0 + i * kNeesSpacing < log.t[k_end]) spaced->push_back(s_h[i]);
      }
      for (size_t i = 0; i < a_h.size() && RowAt(log.t, t0) + Eigen::Index(i) < k_end; ++i) {
        all->push_back(a_h[i]);
      }
    }
  }
}

// detect.nees_mean.constant_force.
void AppendConstantForceClaim(const std::vector<double>& spaced, const std::vector<double>& all,
                              const DetectRuns& d, int nq, std::vector<Claim>* claims) {
  double lo, hi;
  ChiSquareMeanBand(nq, std::max<int>(1, spaced.size()), 0.05, &lo, &hi);
  claims->push_back(
      {"detect.nees_mean.constant_force", "(not in the paper; inside the chi-square 95 % band)",
       Mean(spaced), "1",
       "Mean NEES of tau_hat - Jc(q)^T f (f: a known constant 0.3 N horizontal point load on "
       "the truth body at the middle of segment 1, 2, 3; Jc the nominal Jacobian of the "
       "middle of that segment) over " + std::to_string(spaced.size()) + " samples, one per " +
       Fmt(kNeesSpacing) + " s after 5/gamma of settling in each of " +
       std::to_string(d.force_holds) + " random-pressure holds of " + Fmt(d.force_hold_time) +
       " s per run, " + std::to_string(d.force_runs) + " runs. 95 % band: [" + Fmt(lo) + ", " +
       Fmt(hi) + "]; " + (Mean(spaced) >= lo && Mean(spaced) <= hi ? "inside" : "OUTSIDE") +
       ". Mean over all " + std::to_string(all.size()) + " settled samples: " + Fmt(Mean(all)) +
       ". The error includes the nominal-vs-truth Jacobian mismatch at the load point."});
}

std::vector<Claim> DetectClaims(const Context& ctx) {
  std::vector<Claim> claims;
  const std::filesystem::path data = std::filesystem::path(ctx.out) / "detect";
  std::filesystem::create_directories(data);

  // Every twin run, simulated in parallel.
  const Twin twin = MakeTwin(TwinOptions());
  const Model& nominal = twin.nominal;
  const int nq = nominal.nq();
  TwinProtocolOptions po;
  DetectRuns d = MakeDetectRuns(twin, po, ctx);
  if (!SimulateDetectRuns(twin, ctx.threads, &d, &claims)) return claims;

  // The GP (Algorithm 1 on the training log), then the covariance from the calibration run.
  const TwinPsi psi = TrainTwinPsi(nominal, d.logs[0]);
  if (!psi.gp) {
    claims.push_back({"detect.training_failed", "", 1.0, "1", "fewer than 2 steady states"});
    return claims;
  }
  const TwinLog& calib_log = d.logs[d.i_calib()];
  const Processed calib = RunEstimator(nominal, psi.gp, calib_log, nullptr);
  const CovarianceCalibration cal = CalibrateTauCovariance(
      calib_log.t, calib_log.u, calib.est.tau_hat, calib.gp_var, kTwinGamma);
  const TauCovarianceModel& cm = cal.model;

  // Contact-free evaluation: false alarms and NEES.
  const ContactFreeTally free = EvaluateContactFreeRuns(nominal, psi.gp, cm, d, data);
  AppendContactFreeClaims(free, d, po, nq, CalibrationNote(d, cal), &claims);

  // Known constant forces: NEES of tau_hat - Jc(q)^T f.
  std::vector<double> spaced, all;
  CollectConstantForceNees(nominal, psi.gp, cm, d, &spaced, &all);
  AppendConstantForceClaim(spaced, all, d, nq, &claims);

  // The pole: detection delay and localisation, from the detector's own events.
  PoleData pd{&nominal, psi.gp, &cm, {}, {}, {}, &d.logs[d.i_loc_calib()], &d.loc_calib,
              d.loc_calib_set, data};
  for (int s = 0; s < d.pole_sets; ++s) {
    pd.logs.push_back(&d.logs[d.i_pole() + s]);
    pd.sets.push_back(&d.poles[s]);
    pd.set_seeds.push_back(d.pole_set_seed(s));
  }
  AppendPoleClaims(pd, &claims);
  return claims;
}

}  // namespace

SOFTDOB_REGISTER_CLAIMS(detect, DetectClaims);

}  // namespace softdob::reproduce
