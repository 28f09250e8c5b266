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
//  - pole: the paper's experiment 2 (twin_scenarios.h): detection delay, localisation;
//  - localisation calibration: another pole set (set 100 + seed; its first 6 pushes in
//    --quick) with known contact points: the localiser's chi-square scale near a junction.
// Data in DIR/detect/*.csv.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numeric>
#include <sstream>

#include "benchmarks/reproduce/claims.h"
#include "estimation/contact_detector.h"
#include "estimation/estimate_covariance.h"
#include "estimation/localisation.h"
#include "estimation/twin_scenarios.h"
#include "estimation/twin_training.h"
#include "problems/csv_table.h"
#include "problems/kinematics.h"
#include "problems/twin.h"

namespace softdob::reproduce {
namespace {

constexpr double kAlpha = 0.01;          // nominal false-alarm rate
constexpr double kNeesSpacing = 10.0;    // [s] = 5 / gamma: NEES samples ~independent
constexpr double kOnsetForce = 0.01;     // [N] true ||f_ext|| marking contact onset
constexpr double kWindow = 10.0;         // [s] decision windows for the event rate

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  return std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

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
  ContactDetector det(nq, [] {
    DetectorOptions o;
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

Eigen::Index RowAt(const Eigen::VectorXd& t, double time) {
  const auto it = std::lower_bound(t.data(), t.data() + t.size(), time - 1e-9);
  return std::min<Eigen::Index>(it - t.data(), t.size() - 1);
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

std::vector<Claim> DetectClaims(const Context& ctx) {
  std::vector<Claim> claims;
  const std::filesystem::path data = std::filesystem::path(ctx.out) / "detect";
  std::filesystem::create_directories(data);

  const Twin twin = MakeTwin(TwinOptions());
  const Model& nominal = twin.nominal;
  const int nq = nominal.nq();
  TwinProtocolOptions po;
  const uint64_t s0 = ctx.seed;
  // Sizes: quick / full.
  const int calib_holds = ctx.quick ? 5 : 20;
  const double calib_hold_time = 24.0;  // [s] long holds: the noise term's windows (5/gamma settling + 14 s)
  const int eval_runs = ctx.quick ? 1 : 3;
  const int eval_holds = ctx.quick ? 6 : 10;
  const int pole_sets = ctx.quick ? 1 : 3;
  const int force_runs = ctx.quick ? 3 : 6;  // segments 1..3, (twice in full)
  const double force_hold_time = 16.0;
  const int force_holds = 2;

  std::vector<TwinRun> runs;
  runs.push_back(MakeHoldRun("training", TrainingProgram(po), po, 1));
  runs.push_back(MakeHoldRun("calibration", RandomHolds(po, 1000 + s0, calib_holds, calib_hold_time), po, 3));
  for (int r = 0; r < eval_runs; ++r) {
    runs.push_back(MakeHoldRun("contact_free_" + std::to_string(r),
                               RandomHolds(po, 2000 + s0 + r, eval_holds, po.hold_time), po, 20 + r));
  }
  // Constant known forces: 0.3 N horizontal at the middle of physical segment k (truth
  // sub-segment N/2 of it, s = 0), on from t = 0, over random-pressure holds.
  struct ForceCase {
    int segment;  // 1..3
    Eigen::Vector3d f;
  };
  std::vector<ForceCase> force_cases;
  const int N_sub = twin.options.subsegments;
  for (int r = 0; r < force_runs; ++r) {
    const int seg = 1 + r % 3;
    const double ang = 0.5 + 1.7 * r;  // direction in the horizontal plane
    const Eigen::Vector3d f = 0.3 * Eigen::Vector3d(std::cos(ang), std::sin(ang), 0.0);
    force_cases.push_back({seg, f});
    TwinRun run = MakeHoldRun("constant_force_" + std::to_string(r),
                              RandomHolds(po, 3000 + s0 + r, force_holds, force_hold_time), po, 40 + r);
    PointLoad load;
    load.segment = (seg - 1) * N_sub + N_sub / 2;
    load.s = N_sub % 2 == 0 ? 0.0 : 0.5;
    load.force = [f](double) { return f; };
    run.point_loads.push_back(load);
    runs.push_back(run);
  }
  std::vector<PoleExperiment> poles;
  for (int s = 0; s < pole_sets; ++s) {
    poles.push_back(MakePoleExperiment(twin, po, s));
    runs.push_back(poles.back().run);
  }
  // A separate pole set with known contact points (another chamber pair and push order):
  // calibrates the localiser's chi-square scale near a junction (localisation.h), never
  // evaluated.
  const int loc_calib_set = 100 + static_cast<int>(s0);
  PoleExperiment loc_calib = MakePoleExperiment(twin, po, loc_calib_set);
  if (ctx.quick) {  // its first 6 pushes
    loc_calib.events.resize(std::min<size_t>(6, loc_calib.events.size()));
    const double t_stop = loc_calib.events.back().t_end + 1.0;
    loc_calib.run.options.duration = t_stop;
    std::erase_if(loc_calib.run.breakpoints, [t_stop](double b) { return b >= t_stop; });
  }
  runs.push_back(loc_calib.run);
  runs.back().name = "localisation_calibration";
  std::vector<TwinLog> logs(runs.size());
  ParallelFor(static_cast<int>(runs.size()), ctx.threads,
              [&](int i) { logs[i] = SimulateTwin(twin, runs[i]); });
  for (size_t i = 0; i < logs.size(); ++i) {
    if (!logs[i].ok) {
      claims.push_back({"detect.simulation_failed", "", 1.0, "1", runs[i].name + ": " + logs[i].error});
      return claims;
    }
  }
  const int i_calib = 1, i_eval = 2, i_force = i_eval + eval_runs, i_pole = i_force + force_runs,
            i_loc_calib = i_pole + pole_sets;

  // The GP (Algorithm 1 on the training log), then the covariance from the calibration run.
  const TwinPsi psi = TrainTwinPsi(nominal, logs[0]);
  if (!psi.gp) {
    claims.push_back({"detect.training_failed", "", 1.0, "1", "fewer than 2 steady states"});
    return claims;
  }
  const Processed calib = RunEstimator(nominal, psi.gp, logs[i_calib], nullptr);
  const CovarianceCalibration cal = CalibrateTauCovariance(
      logs[i_calib].t, logs[i_calib].u, calib.est.tau_hat, calib.gp_var, kTwinGamma);
  const TauCovarianceModel& cm = cal.model;
  const std::string cal_note =
      "Covariance (estimate_covariance.h) from the calibration run only (" +
      std::to_string(calib_holds) + " random-pressure holds of " + Fmt(calib_hold_time) +
      " s, seed " + std::to_string(1000 + s0) + "): trace of gamma W/2 " + Fmt(cal.noise_cov.trace()) +
      " N^2 (Theorem 3 term, " + std::to_string(cal.windows) + " hold windows), mean GP variance " +
      Fmt(cal.mean_gp_cov.trace()) + " N^2 scaled by kappa = " + Fmt(cm.gp_variance_scale) + " (by the calibration samples' tail: "
      "exceedance rates of the chi2(9) 90/95/99 % quantiles nearest 10/5/1 %, mismatch sum "
      "log^2(rate/p) " + Fmt(cal.tail_mismatch) + "), model error " + Fmt(cm.model_error.trace()) +
      " N^2 (clipped " + Fmt(cal.clipped_trace) + "), second moment " + Fmt(cal.second_moment.trace()) + " N^2.";

  // Contact-free evaluation: false alarms and NEES.
  int64_t samples = 0, above = 0, in_contact = 0, events = 0, windows = 0, windows_flagged = 0;
  double duration = 0.0;
  std::vector<double> nees_free, nees_free_all;
  for (int r = 0; r < eval_runs; ++r) {
    const TwinLog& log = logs[i_eval + r];
    const Processed p = RunEstimator(nominal, psi.gp, log, &cm);
    for (size_t k = 0; k < p.d2.size(); ++k) {
      ++samples;
      above += p.above[k];
      in_contact += p.in_contact[k];
    }
    events += p.events.size();
    duration += log.t[log.t.size() - 1] - log.t[0];
    for (double w = log.t[0]; w + kWindow <= log.t[log.t.size() - 1] + 1e-9; w += kWindow) {
      ++windows;
      bool hit = false;
      for (const ContactEvent& e : p.events) hit = hit || (e.t_detect >= w && e.t_detect < w + kWindow);
      windows_flagged += hit;
    }
    CollectNees(p, log.t, p.est.tau_hat, log.t[0] + 5.0 / kTwinGamma, &nees_free, &nees_free_all);
    Eigen::MatrixXd out(log.t.size(), 4);
    out.col(0) = log.t;
    out.col(1) = Eigen::Map<const Eigen::VectorXd>(p.d2.data(), p.d2.size());
    for (size_t k = 0; k < p.d2.size(); ++k) {
      out(k, 2) = p.above[k];
      out(k, 3) = p.in_contact[k];
    }
    WriteCsv((data / (runs[i_eval + r].name + "_statistic.csv")).string(),
             {"t", "statistic", "above_on", "in_contact"}, out);
  }
  const double rate = samples ? double(above) / samples : std::nan("");
  const std::string eval_note =
      std::to_string(eval_runs) + " contact-free twin run(s) of " + std::to_string(eval_holds) +
      " random-pressure holds (" + Fmt(po.hold_time) + " s each, ramps included), " +
      Fmt(duration) + " s, " + std::to_string(samples) + " samples at 100 Hz, seeds " +
      std::to_string(2000 + s0) + "..";
  claims.push_back(
      {"detect.false_alarm_rate", "(not in the paper; issue 8: near the nominal 1 %)", rate, "1",
       "DEFINITION: the fraction of contact-free samples whose statistic d2 = tau_hat^T Sigma^-1 "
       "tau_hat exceeds the ON threshold chi2_{0.99}(9) = " + Fmt(ChiSquareQuantile(1 - kAlpha, nq)) +
       ", i.e. the per-sample (marginal) false-alarm probability the chi-square quantile "
       "calibrates; nominal 1 %. It is NOT the rate of declared contacts: tau_hat is low-pass "
       "filtered (correlation time 1/gamma = 2 s), exceedances come in runs, and the minimum "
       "duration (0.2 s) and hysteresis (OFF at the chi2 median) act on those runs. Measured on "
       "the same data: " + std::to_string(events) + " declared false contact events (" +
       Fmt(events / (duration / 60.0)) + " per minute), " + Fmt(double(in_contact) / samples) +
       " of samples inside a declared event, " + std::to_string(windows_flagged) + "/" +
       std::to_string(windows) + " decision windows of " + Fmt(kWindow) +
       " s with a declared event. " + eval_note + ". " + cal_note});
  claims.push_back({"detect.false_events_per_min", "(not in the paper)",
                    events / (duration / 60.0), "1/min",
                    "Declared contact events (hysteresis + minimum duration) per minute on the "
                    "contact-free evaluation runs; measured, not set by alpha (see "
                    "detect.false_alarm_rate). " + eval_note + "."});
  {
    double lo, hi;
    ChiSquareMeanBand(nq, static_cast<int>(nees_free.size()), 0.05, &lo, &hi);
    claims.push_back(
        {"detect.nees_mean.contact_free", "(not in the paper; inside the chi-square 95 % band)",
         Mean(nees_free), "1",
         "Mean NEES of tau_hat (true tau_ext = 0) over " + std::to_string(nees_free.size()) +
             " samples spaced " + Fmt(kNeesSpacing) + " s = 5/gamma apart (correlation e^-5: "
             "~independent), from 10 s on. 95 % band for the mean of " +
             std::to_string(nees_free.size()) + " independent chi2(9) values: [" + Fmt(lo) +
             ", " + Fmt(hi) + "] (chi2(" + std::to_string(nq * nees_free.size()) + ") / " +
             std::to_string(nees_free.size()) + "); " + (Mean(nees_free) >= lo && Mean(nees_free) <= hi ? "inside" : "OUTSIDE") +
             ". Mean over all " + std::to_string(nees_free_all.size()) + " samples: " +
             Fmt(Mean(nees_free_all)) + ". " + eval_note + "."});
  }

  // Known constant forces: NEES of tau_hat - Jc(q)^T f, nominal Jacobian at (segment, 0.5).
  {
    std::vector<double> spaced, all;
    Kinematics kin;
    Eigen::Matrix3Xd jv;
    for (int r = 0; r < force_runs; ++r) {
      const TwinLog& log = logs[i_force + r];
      const Processed p = RunEstimator(nominal, psi.gp, log, &cm);
      Eigen::MatrixXd err = p.est.tau_hat;
      for (Eigen::Index k = 0; k < log.t.size(); ++k) {
        const Eigen::VectorXd q = log.q.row(k).transpose();
        CalcKinematics(nominal, q, &kin);
        CalcBodyPoint(nominal, q, kin, force_cases[r].segment - 1, 0.5, &jv);
        err.row(k) -= (jv.transpose() * force_cases[r].f).transpose();
      }
      // After each hold's ramp, 5/gamma of settling (tau_ext steps in at t = 0).
      for (int h = 0; h < force_holds; ++h) {
        const double t0 = h * force_hold_time + 5.0 / kTwinGamma;
        std::vector<double> s_h, a_h;
        CollectNees(p, log.t, err, t0, &s_h, &a_h);
        const Eigen::Index k_end = RowAt(log.t, (h + 1) * force_hold_time);
        for (size_t i = 0; i < s_h.size(); ++i) {
          if (t0 + i * kNeesSpacing < log.t[k_end]) spaced.push_back(s_h[i]);
        }
        for (size_t i = 0; i < a_h.size() && RowAt(log.t, t0) + Eigen::Index(i) < k_end; ++i) {
          all.push_back(a_h[i]);
        }
      }
    }
    double lo, hi;
    ChiSquareMeanBand(nq, std::max<int>(1, spaced.size()), 0.05, &lo, &hi);
    claims.push_back(
        {"detect.nees_mean.constant_force", "(not in the paper; inside the chi-square 95 % band)",
         Mean(spaced), "1",
         "Mean NEES of tau_hat - Jc(q)^T f (f: a known constant 0.3 N horizontal point load on "
         "the truth body at the middle of segment 1, 2, 3; Jc the nominal Jacobian of the "
         "middle of that segment) over " + std::to_string(spaced.size()) + " samples, one per " +
         Fmt(kNeesSpacing) + " s after 5/gamma of settling in each of " +
         std::to_string(force_holds) + " random-pressure holds of " + Fmt(force_hold_time) +
         " s per run, " + std::to_string(force_runs) + " runs. 95 % band: [" + Fmt(lo) + ", " +
         Fmt(hi) + "]; " + (Mean(spaced) >= lo && Mean(spaced) <= hi ? "inside" : "OUTSIDE") +
         ". Mean over all " + std::to_string(all.size()) + " settled samples: " + Fmt(Mean(all)) +
         ". The error includes the nominal-vs-truth Jacobian mismatch at the load point."});
  }

  // The pole: detection delay and localisation. Per push, the contact part of tau_hat
  // (push_part) and its noise covariance.
  struct PushPart {
    Eigen::Index k_on = -1, k_pk = 0, k_b = 0;
    int ev = -1;
    bool is_new = false;
    double decay = 1.0;
    Eigen::VectorXd tau_c;
    Eigen::MatrixXd noise_c;
  };
  auto push_part = [&](const TwinLog& log, const Processed& p, const PoleEvent& push) {
    PushPart r;
    // Onset: first sample of the push with true ||f_ext|| > kOnsetForce.
    for (Eigen::Index k = RowAt(log.t, push.t_start); k <= RowAt(log.t, push.t_end); ++k) {
      if (log.f_ext.row(k).norm() > kOnsetForce) {
        r.k_on = k;
        break;
      }
    }
    if (r.k_on < 0) return r;
    const double t_on = log.t[r.k_on];
    // The event for this push: declared in [onset - 0.5 s, push end + 2 s] (new), or open
    // at the onset (covering: it began with an earlier push or transient).
    for (size_t i = 0; i < p.events.size(); ++i) {
      const ContactEvent& c = p.events[i];
      if (c.t_detect >= t_on - 0.5 && c.t_detect <= push.t_end + 2.0) {
        r.ev = static_cast<int>(i);
        r.is_new = true;
        break;
      }
      if (c.t_start <= t_on && c.t_end >= t_on) r.ev = static_cast<int>(i);
    }
    // The contact part of tau_hat at the largest statistic in [onset, release + 0.3 s],
    // less the baseline before the onset decayed by exp(-gamma dt) (Theorem 1). For a new
    // event the baseline sample is the event's own (t_before); for a push inside an open
    // event, the sample before the true onset.
    const Eigen::Index k_rel = RowAt(log.t, push.t_release + 0.3);
    r.k_pk = r.k_on;
    for (Eigen::Index k = r.k_on; k <= k_rel; ++k) if (p.d2[k] > p.d2[r.k_pk]) r.k_pk = k;
    r.k_b = std::max<Eigen::Index>(0, r.k_on - 1);
    if (r.ev >= 0 && r.is_new) r.k_b = std::min(r.k_b, RowAt(log.t, p.events[r.ev].t_before));
    r.decay = std::exp(-kTwinGamma * (log.t[r.k_pk] - log.t[r.k_b]));
    r.tau_c = p.est.tau_hat.row(r.k_pk).transpose() - r.decay * p.est.tau_hat.row(r.k_b).transpose();
    // The posture's bias (the model-error and GP terms) cancels in the difference from the
    // baseline; what is left is the noise at the two samples: (1 + decay^2) gamma W / 2.
    r.noise_c = (1.0 + r.decay * r.decay) * 0.5 * kTwinGamma * cm.noise_intensity;
    return r;
  };
  // The overdispersion of the contact part's chi2 at KNOWN points, from the calibration pole
  // set only (each push's contact part at the middle of the pushed segment): the scale of
  // the proximal preference's threshold near a junction (localisation.h).
  ContactChi2Calibration rel;
  {
    const TwinLog& log = logs[i_loc_calib];
    const Processed p = RunEstimator(nominal, psi.gp, log, &cm);
    std::vector<KnownContact> known;
    for (const PoleEvent& push : loc_calib.events) {
      const PushPart r = push_part(log, p, push);
      if (r.k_on < 0) continue;
      known.push_back({log.q.row(r.k_pk).transpose(), r.tau_c, r.noise_c, push.segment - 1, 0.5});
    }
    rel = CalibrateContactChi2Scale(nominal, known);
  }
  LocalisationOptions loc_options;
  loc_options.junction_chi2_scale = rel.scale;
  ContactLocaliser localiser(nominal, loc_options);
  std::vector<double> delays, arc_err, arc_err_unamb, peak_ratio;
  int pushes = 0, detected_new = 0, covered = 0, right_segment = 0, ambiguous = 0,
      pole_false = 0, right_by_seg[3] = {0, 0, 0}, n_by_seg[3] = {0, 0, 0};
  std::vector<std::string> loc_cols = {"set", "push", "segment", "t_onset", "t_detect", "delay",
                                       "seg_hat", "s_hat", "f_hat0", "f_hat1", "f_hat2",
                                       "chi2", "residual_N", "ambiguous", "f_true0", "f_true1", "f_true2"};
  std::vector<std::vector<double>> loc_rows;
  for (int set = 0; set < pole_sets; ++set) {
    const TwinLog& log = logs[i_pole + set];
    const PoleExperiment& exp = poles[set];
    const Processed p = RunEstimator(nominal, psi.gp, log, &cm);
    std::vector<int> event_used(p.events.size(), 0);
    for (size_t e = 0; e < exp.events.size(); ++e) {
      const PoleEvent& push = exp.events[e];
      ++pushes;
      const PushPart part = push_part(log, p, push);
      if (part.k_on < 0) continue;
      const Eigen::Index k_on = part.k_on, k_pk = part.k_pk;
      const int ev = part.ev;
      const double t_on = log.t[k_on];
      double delay = std::nan("");
      if (ev >= 0) {
        event_used[ev] = 1;
        if (part.is_new) {
          ++detected_new;
          delay = p.events[ev].t_detect - t_on;
          delays.push_back(delay);
        } else {
          ++covered;
        }
      }
      const Localisation L = localiser.Localise(log.q.row(k_pk).transpose(), part.tau_c, part.noise_c);
      const int seg = push.segment - 1;
      const bool right = L.best.segment == seg;
      right_segment += right;
      right_by_seg[seg] += right;
      ++n_by_seg[seg];
      ambiguous += L.ambiguous;
      const double err = std::abs(L.best.arc() - (seg + 0.5));
      arc_err.push_back(err);
      if (!L.ambiguous) arc_err_unamb.push_back(err);
      const Eigen::Vector3d f_true = log.f_ext.row(k_pk).transpose();
      // The observer has reached 1 - exp(-gamma (t_pk - t_on)) of a step by the peak.
      const double reached = 1.0 - std::exp(-kTwinGamma * (log.t[k_pk] - t_on));
      if (f_true.norm() > 0.05 && !L.ambiguous) peak_ratio.push_back(L.best.force.norm() / (reached * f_true.norm()));
      loc_rows.push_back({double(set), double(e), double(push.segment), t_on,
                          ev >= 0 ? p.events[ev].t_detect : std::nan(""), delay,
                          double(L.best.segment + 1), L.best.s, L.best.force.x(), L.best.force.y(),
                          L.best.force.z(), L.best.chi2, L.best.residual_norm, double(L.ambiguous),
                          f_true.x(), f_true.y(), f_true.z()});
    }
    for (size_t i = 0; i < p.events.size(); ++i) pole_false += !event_used[i];
  }
  {
    Eigen::MatrixXd M(loc_rows.size(), loc_cols.size());
    for (size_t r = 0; r < loc_rows.size(); ++r) {
      for (size_t c = 0; c < loc_cols.size(); ++c) M(r, c) = loc_rows[r][c];
    }
    WriteCsv((data / "pole_localisation.csv").string(), loc_cols, M);
  }
  const std::string pole_note =
      std::to_string(pole_sets) + " pole set(s) x 12 pushes (twin_scenarios.h: segments 1..3, "
      "(+x, +-y), 2 s holds, 3.5 s gaps, the first while the observer still converges). Onset: "
      "first sample with true ||f_ext|| > 0.01 N. Detector: alpha = 1 % (ON chi2_0.99(9) = " +
      Fmt(ChiSquareQuantile(1 - kAlpha, nq)) + "), OFF at the chi2(9) median, 0.2 s minimum "
      "duration, 0.5 s below OFF to end.";
  claims.push_back({"detect.delay_s", "(the paper detects by eye)", Median(delays), "s",
                    "Median of t_detect - onset over the " + std::to_string(delays.size()) +
                        " pushes detected by a new event (" + std::to_string(detected_new) + "/" +
                        std::to_string(pushes) + " pushes; " + std::to_string(covered) +
                        " more fell inside an event still open from the previous push, whose "
                        "tau_hat decays with time constant 1/gamma = 2 s; " +
                        std::to_string(pole_false) + " events matched no push). " + pole_note});
  claims.push_back({"detect.pole_detection_rate", "100 %", pushes ? double(detected_new + covered) / pushes : 0.0,
                    "1", "Pushes detected by a new event or inside an open one. " + pole_note});
  const std::string loc_note =
      "Per push: tau_hat at the largest statistic in [onset, release + 0.3 s] minus the "
      "baseline before the event (tau_hat there decayed by exp(-gamma dt), Theorem 1), "
      "localised by min ||L^-1 (Jc(q; i, s)^T f - tau)|| (localisation.h: Ceres from s = "
      "0.2, 0.5, 0.8 on each segment, Sigma = L L^T = (1 + decay^2) gamma W / 2 (the noise of the "
      "difference; the posture's bias cancels in it); nested-model preference for the proximal "
      "segment at 5 %, its threshold scaled by " + Fmt(rel.scale) + " when the distal point is "
      "within 0.25 of the junction: the mean chi2 at the known point, " + Fmt(rel.mean_chi2) +
      ", over its dof " + std::to_string(rel.dof) + " on a separate calibration pole set (set " +
      std::to_string(loc_calib_set) + ", " + std::to_string(rel.contacts) + " pushes)). The pole "
      "pushes the middle of a truth segment (s = 0.5). Right segment by segment: " +
      std::to_string(right_by_seg[0]) + "/" + std::to_string(n_by_seg[0]) + ", " +
      std::to_string(right_by_seg[1]) + "/" + std::to_string(n_by_seg[1]) + ", " +
      std::to_string(right_by_seg[2]) + "/" + std::to_string(n_by_seg[2]) + "; " +
      std::to_string(ambiguous) + " flagged ambiguous. Per push: DIR/detect/pole_localisation.csv.";
  claims.push_back({"localise.segment_accuracy", "(not in the paper; issue 8 aims >= 0.95)",
                    pushes ? double(right_segment) / pushes : 0.0, "1", loc_note});
  claims.push_back(
      {"localise.arc_error", "(not in the paper)", Median(arc_err), "segment lengths",
       "Median |(i_hat + s_hat) - (i + 0.5)| over all pushes (segment lengths along the body). "
       "Over the " + std::to_string(arc_err_unamb.size()) + " pushes not flagged ambiguous: " +
       Fmt(Median(arc_err_unamb)) + ". On segment 1, with 3 coordinates (dx, dy, dL), a "
       "force has 3 components plus s against 3 equations: every s on it explains tau_hat "
       "equally (flagged ambiguous), so its s is not identifiable from tau_hat alone. " + loc_note});
  claims.push_back({"localise.force_ratio", "(not in the paper)", Median(peak_ratio), "1",
                    "Median over unambiguous localisations with ||f_true|| > 0.05 N at the peak of ||f_hat|| / ((1 - exp(-gamma (t_peak - onset))) ||f_true||) at the "
                    "localised point: the force magnitude against what a first-order observer "
                    "can have reached by then. " + loc_note});
  return claims;
}

}  // namespace

SOFTDOB_REGISTER_CLAIMS(detect, DetectClaims);

}  // namespace softdob::reproduce
