// Issue 5's claims: the learned observer (eq. 14, sign corrected) trained by Algorithm 1 on
// the digital twin of the paper's arm (problems/twin.h, Sec. IV-B protocol in
// estimation/twin_scenarios.h), and Theorem 3's variance.
//
// Every number is measured on the twin: the truth model (12 PCC sub-segments, stiffness
// varying along, stiffening, +-4 % chamber gains) is simulated, its mocap frames (100 Hz,
// 0.2 mm / 0.2 deg noise) are mapped to the nominal 3-segment coordinates, and the observers
// use only the nominal model, q and u. Figures: DIR/figures/twin_fig5.png (Fig. 5 layout)
// and twin_fig8_set*.png (Fig. 8 layout); data in DIR/twin/*.csv.
//
// The pole claims (twin.pole.*) run the library's estimator (estimator.h, what
// softdob_estimate runs: this learned observer, a covariance calibrated on a separate
// contact-free run, the chi-square detector, each event localised from its settled load) on
// EVALUATION pole sets (TwinPoleSet: drawn after every rule was designed, none of the detect
// group's), and score its events with the evaluation protocol (EvaluateEvents,
// estimation/evaluation.h): a push is detected when an event starts in it, masked pushes are
// not detected, and the alignment is the cosine between the localised force and the true
// force over the event's plateau. No true onset, release or segment chooses a sample, a
// segment or a window: the truth only matches and scores.

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "benchmarks/reproduce/claim_util.h"
#include "benchmarks/reproduce/claims.h"
#include "benchmarks/reproduce/pole_contacts.h"
#include "estimation/algorithm1.h"
#include "estimation/cartesian_force.h"
#include "estimation/estimator.h"
#include "estimation/evaluation.h"
#include "estimation/learned_observer.h"
#include "estimation/theorem3_monte_carlo.h"
#include "estimation/twin_scenarios.h"
#include "estimation/internal/estimate_report.h"
#include "estimation/internal/twin_training.h"
#include "identification/identify.h"
#include "learning/gp_io.h"
#include "problems/csv_table.h"
#include "problems/dynamics.h"
#include "problems/internal/gnuplot.h"
#include "problems/model_io.h"
#include "problems/twin.h"

namespace softdob::reproduce {
namespace {

constexpr double kGamma = kTwinGamma;   // [1/s], the paper's arm
constexpr double kSettleWindow = 1.0;   // [s] mean over the last second of a hold

// GP input u [bar] (learned_observer.h, GpInput::kU). With q or (q, u) and 9 training
// samples, the fitted length scales on q are ~e^-10 m, far below the mocap noise (0.2 mm),
// so Psi_hat(noisy q) falls back to the GP mean and the in-sample error barely drops.
GpInputOptions Inputs() { return TwinGpInputs(); }  // estimation/twin_training.h

// Mean of rows [k0, k1] of M.
Eigen::VectorXd MeanRows(const Eigen::MatrixXd& M, Eigen::Index k0, Eigen::Index k1) {
  return M.middleRows(k0, k1 - k0 + 1).colwise().mean().transpose();
}

// Mean ||f_hat|| at the tip (segment 3, s = 1) of the estimate averaged over the last second
// of each hold, and the configuration-space mean ||tau_hat||.
struct HoldErrors {
  double force = 0.0;   // [N] mean over holds
  double tau = 0.0;     // [N]
  std::vector<double> per_hold;
};
HoldErrors CalcHoldErrors(const Model& nominal, const TwinLog& log, const EstimateLog& est,
                          const HoldProgram& program) {
  CartesianForceMapper mapper(nominal);
  HoldErrors e;
  for (size_t h = 0; h < program.start.size(); ++h) {
    const double t1 = program.start[h] + program.hold_time - 0.011;
    const Eigen::Index k1 = RowAt(log.t, t1), k0 = RowAt(log.t, t1 - kSettleWindow);
    const Eigen::VectorXd tau = MeanRows(est.tau_hat, k0, k1);
    const Eigen::VectorXd q = MeanRows(log.q, k0, k1);
    const CartesianForce f = mapper.Map(q, tau, 2, 1.0);
    e.per_hold.push_back(f.force.norm());
    e.force += f.force.norm();
    e.tau += tau.norm();
  }
  e.force /= program.start.size();
  e.tau /= program.start.size();
  return e;
}

// gate: softdob's confidence gating of Psi_hat (learned_observer.h); the paper's experiments
// run without it (TwinGpInputs).
EstimateLog RunLearned(const Model& nominal, const std::shared_ptr<learning::MultiOutputGp>& gp,
                       const TwinLog& log, bool gate = false) {
  GpInputOptions inputs = Inputs();
  inputs.gate = gate;
  auto obs = MakeLearnedConstantGainObserver(
      nominal, kGamma,
      gp ? std::make_shared<GpCorrection>(gp, nominal.nq(), nominal.nu(), inputs) : nullptr);
  return RunObserver(obs.get(), log.t, log.q, log.u);
}

void WriteSeries(const std::filesystem::path& path, const TwinLog& log, const EstimateLog& est,
                 const Eigen::MatrixXd& f_hat) {
  std::vector<std::string> cols = {"t"};
  for (int i = 0; i < 9; ++i) cols.push_back("tau_hat" + std::to_string(i));
  for (int i = 0; i < 3; ++i) cols.push_back("f_hat" + std::to_string(i));
  for (int i = 0; i < 3; ++i) cols.push_back("f_ext" + std::to_string(i));
  Eigen::MatrixXd M(log.t.size(), cols.size());
  M.col(0) = log.t;
  M.middleCols(1, 9) = est.tau_hat;
  M.middleCols(10, 3) = f_hat;
  M.middleCols(13, 3) = log.f_ext;
  WriteCsv(path.string(), cols, M);
}

// Fig. 5 layout: tau_hat over time, no contact (left) and contact (right).
void PlotFig5(const std::filesystem::path& fig, const std::filesystem::path& a,
              const std::filesystem::path& b) {
  std::ostringstream s;
  s << GnuplotHeader(fig.string(), 1400, 800) << "set multiplot layout 2,2\n";
  const char* labels[] = {"dx_1", "dy_1", "dL_1", "dx_2", "dy_2", "dL_2", "dx_3", "dy_3", "dL_3"};
  for (int panel = 0; panel < 2; ++panel) {
    const std::string f = (panel == 0 ? a : b).string();
    s << "set title '" << (panel == 0 ? "chamber 2 at 50 kPa (no contact)" : "chamber 2 at 75 kPa (table edge)")
      << ": learned observer tau\\_hat'\nset xlabel 't [s]'\nset ylabel 'tau\\_hat [N]'\n"
      << "set datafile separator ','\nplot ";
    for (int i = 0; i < 9; ++i) {
      s << (i ? ", " : "") << "'" << f << "' using 1:" << 2 + i << " with lines title '" << labels[i] << "'";
    }
    s << "\n";
  }
  for (int panel = 0; panel < 2; ++panel) {
    const std::string f = (panel == 0 ? a : b).string();
    s << "set title 'Cartesian force at the tip of segment 3 (solid: f\\_hat, dashed: true)'\n"
      << "set ylabel 'f [N]'\nplot '" << f << "' using 1:11 with lines lc 1 title 'x', '" << f
      << "' using 1:12 with lines lc 2 title 'y', '" << f
      << "' using 1:13 with lines lc 3 title 'z', '" << f
      << "' using 1:14 with lines dt 2 lc 1 notitle, '" << f
      << "' using 1:15 with lines dt 2 lc 2 notitle, '" << f
      << "' using 1:16 with lines dt 2 lc 3 notitle\n";
  }
  s << "unset multiplot\n";
  RunGnuplot(fig.string(), s.str());
}

// Fig. 8 layout: tau_hat over time and the Cartesian force at the point the localiser found
// for the latest event (LocalisedForces), with the pole pushes shaded (the truth, display only).
void PlotFig8(const std::filesystem::path& fig, const std::filesystem::path& data,
              const std::vector<PoleEvent>& events) {
  std::ostringstream s;
  s << GnuplotHeader(fig.string(), 1400, 900) << "set multiplot layout 2,1\n";
  int obj = 1;
  for (const PoleEvent& e : events) {
    s << "set object " << obj++ << " rect from " << e.t_start << ", graph 0 to " << e.t_end
      << ", graph 1 fc rgb '" << (e.direction.y() > 0 ? "#d0e8ff" : "#ffe0d0")
      << "' fs solid 0.6 noborder behind\n";
    s << "set label " << obj << " 'S" << e.segment << (e.direction.y() > 0 ? "+" : "-")
      << "' at " << e.t_start << ", graph 0.95\n";
  }
  const std::string f = data.string();
  s << "set datafile separator ','\nset xlabel 't [s]'\n"
    << "set title 'learned observer tau\\_hat (blue: push toward (+x,+y), orange: (+x,-y))'\n"
    << "set ylabel 'tau\\_hat [N]'\nplot ";
  for (int i = 0; i < 9; ++i) {
    s << (i ? ", " : "") << "'" << f << "' using 1:" << 2 + i << " with lines title 'tau" << i << "'";
  }
  s << "\nset title 'Cartesian force at the point localised for the latest event (solid: f\\_hat, dashed: true)'\n"
    << "set ylabel 'f [N]'\nplot '" << f << "' using 1:11 with lines lc 1 title 'x', '" << f
    << "' using 1:12 with lines lc 2 title 'y', '" << f << "' using 1:13 with lines lc 3 title 'z', '"
    << f << "' using 1:14 with lines dt 2 lc 1 notitle, '" << f
    << "' using 1:15 with lines dt 2 lc 2 notitle, '" << f
    << "' using 1:16 with lines dt 2 lc 3 notitle\nunset multiplot\n";
  RunGnuplot(fig.string(), s.str());
}

// The pole sets the twin group scores: 200 + 10 seed + 5 + k (215, 216 for seed 1; the first
// only in --quick). They are EVALUATION sets: drawn when the twin claims were moved to the
// evaluation protocol, after every rule they are scored with (the detector and its baseline
// fix, the localiser and its junction rule, the protocol's matching) had been designed, and
// looked at by none of those designs. Until then this group scored sets 0 and 1, which
// claims_detect.cc calls tuning sets (the junction rule and the detector's baseline fix were
// designed on their misses). The detect group evaluates 200 + 10 seed + 0..2 and calibrates
// its localiser on 100 + seed, so these are none of its sets, for any seed.
int TwinPoleSet(uint64_t seed, int k) {
  CHECK(k >= 0 && k < 5) << "pole set offset " << k;
  return 200 + 10 * static_cast<int>(seed) + 5 + k;
}

// The library's estimator (estimator.h, what softdob_estimate runs) as the pole claims use
// it: the learned observer of the other twin claims (eq. 14, gamma 0.5, Psi_hat = the GP),
// the per-sample threshold test at alpha = 1 % and each event localised when it ends (its settled
// contact load and the contact inference, docs/contact.md).
EstimatorOptions PoleEstimatorOptions(const std::shared_ptr<learning::MultiOutputGp>& gp) {
  EstimatorOptions o;
  o.observer = ObserverKind::kLearned;
  o.gamma0 = kGamma;
  o.gp = gp;
  o.gp_inputs = Inputs();
  // The paper's experiment 2 with the per-sample threshold test at alpha = 1 % (its
  // calibration log holds no motion, which the change test's thresholds need; the change
  // test is scored by the heldout group).
  o.detector.method = DetectionMethod::kThreshold;
  o.detector.false_alarm_rate = 0.01;
  o.localise = true;
  return o;
}

// The estimator over a pole log: tau_hat per sample and the localised events.
struct PoleRun {
  Eigen::MatrixXd tau_hat;  // samples x nq [N]
  std::vector<LocalisedEvent> events;
};
PoleRun RunPoleEstimator(const Model& nominal, const EstimatorOptions& o, const TwinLog& log) {
  Estimator est(nominal, o);
  PoleRun r;
  r.tau_hat.setZero(log.t.size(), nominal.nq());
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    const EstimatorOutput& out = est.Update(log.t[k], log.q.row(k).transpose(), log.u.row(k).transpose());
    if (out.estimate) r.tau_hat.row(k) = out.estimate->tau_hat.transpose();
  }
  est.Finish();
  r.events = est.events();
  return r;
}

// f_hat (pinv(Jc^T) tau_hat) at the point the localiser found for the latest event started
// (zero before the first event): the Fig. 8 layout's force panel, chosen by the estimate alone.
Eigen::MatrixXd LocalisedForces(const Model& nominal, const TwinLog& log, const PoleRun& run) {
  CartesianForceMapper mapper(nominal);
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(log.t.size(), 3);
  size_t next = 0;
  int cur = -1;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    while (next < run.events.size() && run.events[next].event.t_start <= log.t[k]) cur = static_cast<int>(next++);
    if (cur < 0) continue;
    const ContactCandidate& b = run.events[cur].localisation.best;
    f.row(k) = mapper.Map(log.q.row(k).transpose(), run.tau_hat.row(k).transpose(), b.segment, b.s)
                   .force.transpose();
  }
  return f;
}

struct PoleStats {
  Evaluation total;  // EvaluateEvents over the sets (Accumulate)
  int pushes = 0, untouched = 0;
  std::vector<double> align_pos, align_neg;  // per detected push, by push direction
  // The same force's cosine with the push direction (the paper's (1, +-1, 0) / sqrt 2),
  // every detected push: no true force needed at the sample.
  std::vector<double> push_pos, push_neg;
};

// One pole set by the evaluation protocol (EvaluateEvents, the held-out group's rule): an
// event starts in a push when t_on - 0.2 s <= t_start <= t_off, one event per push; a push
// only covered by an earlier event is masked, not detected; a false event overlaps no push's
// [t_on - 0.2 s, t_off + 0.2 s]. Alignment: the cosine between the localised force (the
// contact inference on the event's settled load) and the true force averaged over the same
// plateau (when ||f_true|| >= 0.05 N). The truth matches and scores only.
void ScorePoleSet(const TwinLog& log, const PoleExperiment& exp, const PoleRun& run, PoleStats* st) {
  std::vector<int> push_of;
  const std::vector<TrueContact> contacts = PushContacts(log, exp.events, &push_of);
  const Evaluation e = EvaluateEvents(contacts, ScoredEventsOf(run.events, true), log.t, log.f_ext);
  st->pushes += static_cast<int>(exp.events.size());
  st->untouched += static_cast<int>(exp.events.size() - contacts.size());
  for (size_t c = 0; c < contacts.size(); ++c) {
    const EventMatch& m = e.matches[c];
    if (m.status != MatchStatus::kDetected) continue;
    const Eigen::Vector3d& dir = exp.events[push_of[c]].direction;
    const Eigen::Vector3d& f = run.events[m.event].localisation.best.force;
    if (f.norm() > 0) (dir.y() > 0 ? st->push_pos : st->push_neg).push_back(f.normalized().dot(dir));
    if (m.force_scored) (dir.y() > 0 ? st->align_pos : st->align_neg).push_back(m.direction_cosine);
  }
  Accumulate(e, &st->total);
}

// Theorem 3 on the paper's simulation robot (3 segments, K = D = 3 I) with an unmodelled
// Psi(q) = -0.4 q + 0.02 and Psi_hat = Psi: model (13) with white noise W of intensity
// sigma^2, Euler-Maruyama at h (every step sampled), learned observer gamma = 10
// (estimation/theorem3_monte_carlo.h, as the Theorem 3 test).
Theorem3Result Theorem3OnPaperRobot(double duration) {
  Model m;
  m.name = "paper_simulation";
  for (int i = 0; i < 3; ++i) m.segments.push_back({0.1, 0.1, 0.1, false});
  m.stiffness = 3.0 * Eigen::MatrixXd::Identity(6, 6);
  m.damping = 3.0 * Eigen::MatrixXd::Identity(6, 6);
  m.gravity = Eigen::Vector3d(0, 0, 9.81);
  ChooseQuadrature(&m);
  Eigen::VectorXd u(6);
  u << 0.05, -0.05, 0.05, -0.05, 0.05, -0.05;
  Theorem3Options o;  // sigma = 0.1, gamma = 10, h = 2 ms, the first 2 s skipped, seed 42
  o.duration = duration;
  return RunTheorem3MonteCarlo(
      m, u,
      [](const Eigen::VectorXd& q, Eigen::VectorXd* psi) {
        *psi = -0.4 * q + Eigen::VectorXd::Constant(q.size(), 0.02);
      },
      o);
}

// The twin's experiments (Sec. IV-B protocol) and their simulated logs, one per run.
struct TwinRuns {
  TwinProtocolOptions po;
  HoldProgram training, held_out;
  TableExperiment table;
  std::vector<PoleExperiment> poles;
  std::vector<int> pole_sets;  // their set seeds (TwinPoleSet)
  uint64_t seed = 1;           // the run's --seed
  int calib_holds = 0;         // the calibration run's holds (24 s each)
  // training, held_out, table (no contact, contact), calibration, poles
  std::vector<TwinRun> runs;
  std::vector<TwinLog> logs;  // one per run
  const TwinLog& train_log() const { return logs[0]; }
  const TwinLog& held_log() const { return logs[1]; }
  const TwinLog& table50() const { return logs[2]; }
  const TwinLog& table75() const { return logs[3]; }
  const TwinLog& calib_log() const { return logs[4]; }
  const TwinLog& pole_log(size_t s) const { return logs[5 + s]; }
};

TwinRuns MakeTwinRuns(const Twin& twin, bool quick, uint64_t seed) {
  TwinRuns r;
  r.seed = seed;
  if (quick) r.po.held_out_holds = 4;
  r.training = TrainingProgram(r.po);
  r.held_out = HeldOutProgram(r.po);
  r.table = MakeTableExperiment(twin, r.po);
  // The pole claims' covariance: contact-free random-pressure holds of 24 s (the noise
  // term's windows), the detect group's calibration run (same program and mocap seed).
  TwinProtocolOptions pc = r.po;
  r.calib_holds = quick ? 5 : 20;
  pc.held_out_seed = 1000 + seed;
  pc.held_out_holds = r.calib_holds;
  pc.hold_time = 24.0;
  const int pole_sets = quick ? 1 : 2;
  for (int s = 0; s < pole_sets; ++s) {
    r.pole_sets.push_back(TwinPoleSet(seed, s));
    r.poles.push_back(MakePoleExperiment(twin, r.po, r.pole_sets.back()));
  }
  r.runs = {MakeHoldRun("training", r.training, r.po, 1),
            MakeHoldRun("held_out", r.held_out, r.po, 2), r.table.no_contact, r.table.contact,
            MakeHoldRun("calibration", HeldOutProgram(pc), pc, 3)};
  for (const auto& p : r.poles) r.runs.push_back(p.run);
  return r;
}

// All twin runs, in parallel; each log into DIR/twin/NAME_log.csv. False (with a
// twin.simulation_failed claim) when a run failed.
bool SimulateTwinRuns(const Twin& twin, int threads, const std::filesystem::path& data,
                      TwinRuns* r, std::vector<Claim>* claims) {
  r->logs.assign(r->runs.size(), TwinLog());
  ParallelFor(static_cast<int>(r->runs.size()), threads,
              [&](int i) { r->logs[i] = SimulateTwin(twin, r->runs[i]); });
  for (size_t i = 0; i < r->logs.size(); ++i) {
    if (!r->logs[i].ok) {
      claims->push_back({"twin.simulation_failed", "", 1.0, "1", r->runs[i].name + ": " + r->logs[i].error});
      return false;
    }
    WriteCsv((data / (r->runs[i].name + "_log.csv")).string(), TwinLogColumns(), TwinLogTable(r->logs[i]));
  }
  return true;
}

// Psi_hat: Algorithm 1 over the training log, the GP (null when the fit failed) saved to
// DIR/twin/gp.yaml.
struct TrainedGp {
  TrainingResult tr;
  std::shared_ptr<learning::MultiOutputGp> gp;
  double fit_residual = 0.0;  // the GP at its own samples: max |Psi_hat(x_i) - y_i| [N]
};

TrainedGp TrainGp(const Model& nominal, const TwinLog& train_log, const std::filesystem::path& data) {
  // Mocap noise makes ||qhat'|| ~ 3e-3 m/s (K q noise through D^-1): low-pass 0.5 s, eps
  // 3e-3 m/s; the dwell (8 s = 4 / gamma) covers the observer's settling (algorithm1.h).
  // Shared with the detection claims: estimation/twin_training.h.
  Algorithm1Trainer trainer(nominal, kGamma, TwinAlgorithm1Options());
  TrainedGp g;
  g.tr = RunAlgorithm1(&trainer, train_log.t, train_log.q, train_log.u);
  learning::MultiOutputFitSummary fit;
  if (!trainer.Refit(&fit)) return g;
  learning::SaveGp(*trainer.gp(), (data / "gp.yaml").string(),
                   MakeGpInputRecord(Inputs(), nominal.nq(), nominal.nu()));
  g.gp = trainer.gp();
  learning::PredictWorkspace ws;
  Eigen::VectorXd mean;
  for (const TrainingSample& smp : g.tr.samples) {
    g.gp->Predict(smp.x, &mean, nullptr, &ws);
    g.fit_residual = std::max(g.fit_residual, (mean - smp.y).cwiseAbs().maxCoeff());
  }
  return g;
}

// The hold-error claims' common note (followed by the configuration-space ||tau_hat||).
const std::string kHoldErrorNote =
    " Mean over holds of ||f_hat|| at the tip of segment 3 (truncated pinv of Jc^T), tau_hat "
    "averaged over each hold's last second; contact-free, so f_hat is the error. "
    "Configuration space mean ||tau_hat||: ";

// twin.gp_error_*: contact-free errors with / without the GP, held-out and in-sample.
void AppendGpErrorClaims(const Model& nominal, const TwinRuns& r, const TrainedGp& g,
                         std::vector<Claim>* claims) {
  const TwinLog &train_log = r.train_log(), &held_log = r.held_log();
  const HoldErrors in_without = CalcHoldErrors(nominal, train_log, RunLearned(nominal, nullptr, train_log), r.training);
  const HoldErrors in_with = CalcHoldErrors(nominal, train_log, RunLearned(nominal, g.gp, train_log), r.training);
  const HoldErrors out_without = CalcHoldErrors(nominal, held_log, RunLearned(nominal, nullptr, held_log), r.held_out);
  const HoldErrors out_with = CalcHoldErrors(nominal, held_log, RunLearned(nominal, g.gp, held_log), r.held_out);
  const std::string train_note = std::to_string(g.tr.samples.size()) +
                                 " steady-state samples appended by Algorithm 1 (gamma 0.5, "
                                 "||qhat'|| low-passed 0.5 s < 3e-3 m/s with u held for 8 s, "
                                 "one per hold, 9 holds of " +
                                 Fmt(r.po.hold_time) + " s); GP input u [bar] (with q or (q, u) the fitted q length scales, ~45 um, fall below the "
                                 "0.2 mm mocap noise and the in-sample error stays ~0.65 N in configuration space), SE-ARD kernel.";
  const std::string& err_note = kHoldErrorNote;
  claims->push_back({"twin.gp_error_without", "1.27 N (paper, in-sample)", out_without.force, "N",
                     "Held-out: " + std::to_string(r.held_out.start.size()) +
                         " seeded holds, the four chamber pressures U(0, 100 kPa), equal in all "
                         "segments." + err_note + Fmt(out_without.tau) + " N."});
  claims->push_back({"twin.gp_error_with", "0.07 N (paper, in-sample)", out_with.force, "N",
                     "Held-out, learned observer (eq. 14)." + err_note + Fmt(out_with.tau) +
                         " N. " + train_note});
  claims->push_back({"twin.gp_error_without_insample", "1.27 N", in_without.force, "N",
                     "The 9 training holds." + err_note + Fmt(in_without.tau) + " N."});
  claims->push_back({"twin.gp_error_with_insample", "0.07 N", in_with.force, "N",
                     "The 9 training holds, learned observer." + err_note + Fmt(in_with.tau) +
                         " N. The GP at its own samples: max |Psi_hat(x_i) - y_i| = " +
                         Fmt(g.fit_residual) + " N."});
  // The same GP with softdob's confidence gating (issue 19; defaults 0.05 / 0.5, set from
  // the kernel's geometry before any of these runs): the paper's claims above run without it.
  const HoldErrors in_gated = CalcHoldErrors(nominal, train_log, RunLearned(nominal, g.gp, train_log, true), r.training);
  const HoldErrors out_gated = CalcHoldErrors(nominal, held_log, RunLearned(nominal, g.gp, held_log, true), r.held_out);
  claims->push_back({"twin.gp_error_with_gated", "(not in the paper)", out_gated.force, "N",
                     "As twin.gp_error_with (held-out holds) with Psi_hat gated by the GP's certainty "
                     "(learned_observer.h, --gp_gate). Ratio to the nominal observer: " +
                         Fmt(out_gated.force / out_without.force) + " (ungated " +
                         Fmt(out_with.force / out_without.force) + ")." + err_note + Fmt(out_gated.tau) + " N."});
  claims->push_back({"twin.gp_error_with_insample_gated", "(not in the paper)", in_gated.force, "N",
                     "As twin.gp_error_with_insample (the 9 training holds) with the gate. Reduction from the "
                     "nominal observer: " + Fmt(in_without.force / in_gated.force) + " x (ungated " +
                         Fmt(in_without.force / in_with.force) + " x)." + err_note + Fmt(in_gated.tau) + " N."});
}

// Issue 6: softdob_identify's statics (stiffness per segment, actuation fixed) and damping
// (shooting on model (2) after each hold change) on the training log itself, from a start
// 50 % off; a second statics fit with a free global moment slope gives the actuation claim.
// Model and summary into DIR/twin/identified_model.yaml, identified_summary.json.
struct IdentifiedTwin {
  IdentificationResult ir;        // per-segment stiffness, fixed slope, damping
  IdentificationResult ir_slope;  // statics with one global moment slope free
  double k_slope_mean = 0.0;      // mean bending stiffness of ir_slope [N/m]
};

IdentifiedTwin IdentifyTwin(const Model& nominal, const TwinLog& train_log, int threads,
                            const std::filesystem::path& data) {
  IdentLog il;
  il.name = "twin training log";
  il.t = train_log.t;
  il.q = train_log.q;
  il.u = train_log.u;
  Model start = nominal;
  start.stiffness *= 0.5;
  start.damping = 250.0 * Eigen::MatrixXd::Identity(nominal.nq(), nominal.nq());
  // Actuation fixed at the nominal slope for the model the pipeline uses: with a free
  // slope, stiffness and slope trade off (only gravity separates them, see the
  // actuation claim), which the learned observer pays for.
  IdentificationOptions io;
  io.stiffness = StiffnessParametrisation::kPerSegment;
  io.actuation = ActuationParametrisation::kFixed;
  io.rest.q_threshold = 2e-3;  // 0.2 mm mocap noise through the inverse map: ~10 sigma
  io.num_threads = threads;
  IdentifiedTwin id;
  id.ir = Identify(start, {il}, io);
  IdentificationOptions io_slope = io;
  io_slope.actuation = ActuationParametrisation::kGlobalSlope;
  Model start_slope = start;
  start_slope.chamber_moment_slope *= 1.5;
  id.ir_slope = IdentifyStatics(start_slope, {il}, io_slope);
  for (int s = 0; s < 3; ++s) id.k_slope_mean += id.ir_slope.model.stiffness(3 * s, 3 * s) / 3;
  WriteFileAtomic((data / "identified_summary.json").string(), FormatSummaryJson(id.ir, io));
  WriteModelFile((data / "identified_model.yaml").string(), id.ir.model);
  return id;
}

// ident.*: the identified parameters against the nominal ones.
void AppendIdentificationClaims(const Model& nominal, const IdentifiedTwin& id,
                                std::vector<Claim>* claims) {
  const IdentificationResult& ir = id.ir;
  double k_err = 0, d_err = 0, a_err = 0, d_bend_err = 0;
  int d_used = 0;
  std::ostringstream kv, dv;
  for (const ParameterEstimate& p : ir.parameters) {
    if (p.unit == "N/m") {
      k_err = std::max(k_err, std::abs(p.value / nominal.stiffness(0, 0) - 1));
      kv << " " << Fmt(p.value) << " (se " << Fmt(p.std_error) << ")";
    }
  }
  for (int i = 0; i < nominal.nq(); ++i) {
    const ParameterEstimate& p = ir.parameters[ir.parameters.size() - nominal.nq() + i];
    dv << " " << Fmt(p.value) << (p.identifiable ? "" : "*");
    if (!p.identifiable) continue;
    d_err = std::max(d_err, std::abs(p.value / nominal.damping(i, i) - 1));
    if (i % 3 != 2 && i >= 3) {
      d_bend_err = std::max(d_bend_err, std::abs(p.value / nominal.damping(i, i) - 1));
    }
    ++d_used;
  }
  a_err = std::abs(id.ir_slope.model.chamber_moment_slope / nominal.chamber_moment_slope - 1);
  const std::string truth_note =
      " 'True' is the paper's nominal value: the twin's truth has 4 sub-segments per "
      "segment whose series stiffness and damping equal the nominal ones, +-20 % along the "
      "segment, stiffening, and chamber gains 1 + 4 % N(0,1), so a 3-segment PCC model "
      "has no exact true value; the nominal one is what an ideal identification would "
      "approach. From a start at 0.5 K, D = 250 N s/m (nominal slope, fixed); training "
      "log (9 holds, 0.2 mm mocap noise); model and summary in twin/identified_model.yaml, identified_summary.json (" +
      std::to_string(ir.warnings.size()) + " warnings), " + Fmt(ir.seconds) + " s.";
  claims->push_back({"ident.stiffness_rel_error", "(the paper took K from its ref. [4])",
                     k_err, "1",
                     "max |k / 4241 N/m - 1| over the 6 per-segment stiffnesses (bending, "
                     "elongation):" + kv.str() + " N/m." + truth_note});
  claims->push_back({"ident.actuation_rel_error", "(not in the paper)", a_err, "1",
                     "|slope / 1.80682e-6 N m/Pa - 1|: statics with one global moment slope "
                     "free (start 1.5 x) beside the per-segment stiffness: slope " +
                         Fmt(id.ir_slope.model.chamber_moment_slope) +
                         " N m/Pa with mean bending stiffness " + Fmt(id.k_slope_mean) +
                         " N/m: their ratio is " +
                         Fmt(id.ir_slope.model.chamber_moment_slope / id.k_slope_mean /
                             (nominal.chamber_moment_slope / nominal.stiffness(0, 0))) +
                         " x the nominal one. On these holds only gravity separates slope "
                         "from stiffness, so they trade off (correlation in the summary)." +
                         truth_note});
  claims->push_back({"ident.damping_rel_error", "(not in the paper)", d_err, "1",
                     "max |d_i / d_i,nominal - 1| over the " + std::to_string(d_used) +
                         " identifiable damping coordinates (values [N s/m], * = flagged not "
                         "identifiable, excluded):" + dv.str() + ". Bending of segments 2 "
                         "and 3 alone: " + Fmt(d_bend_err) + ". Fitted over each hold "
                         "change (the 0.5 s pressure ramp is one input-change episode) and up "
                         "to 5 time constants after it (" +
                         std::to_string(ir.stages.back().rk4_substeps) +
                         " RK4 substep(s)); output error RMS " +
                         Fmt(ir.stages.back().rms_before) + " -> " +
                         Fmt(ir.stages.back().rms_after) + " m against 0.2 mm mocap noise: "
                         "the 9 hold changes are this log's only transients." + truth_note});
}

// twin.gp_error_*_identified: Algorithm 1 and the held-out errors again with the identified
// model in place of the nominal one.
void AppendIdentifiedGpClaims(const Model& identified, const TwinRuns& r,
                              std::vector<Claim>* claims) {
  const std::string& err_note = kHoldErrorNote;
  const TwinLog &train_log = r.train_log(), &held_log = r.held_log();
  Algorithm1Trainer trainer_id(identified, kGamma, TwinAlgorithm1Options());
  const TrainingResult tr_id = RunAlgorithm1(&trainer_id, train_log.t, train_log.q, train_log.u);
  learning::MultiOutputFitSummary fit_id;
  if (!trainer_id.Refit(&fit_id)) {
    claims->push_back({"twin.gp_error_with_identified", "0.07 N", std::nan(""), "N",
                       "Algorithm 1 found fewer than 2 steady states with the identified model"});
    return;
  }
  const std::shared_ptr<learning::MultiOutputGp> gp_id = trainer_id.gp();
  const HoldErrors id_without =
      CalcHoldErrors(identified, held_log, RunLearned(identified, nullptr, held_log), r.held_out);
  const HoldErrors id_with =
      CalcHoldErrors(identified, held_log, RunLearned(identified, gp_id, held_log), r.held_out);
  claims->push_back({"twin.gp_error_without_identified", "1.27 N (paper, nominal model)",
                     id_without.force, "N",
                     "As twin.gp_error_without (held-out), on the identified model." +
                         err_note + Fmt(id_without.tau) + " N."});
  claims->push_back({"twin.gp_error_with_identified", "0.07 N (paper, nominal model)",
                     id_with.force, "N",
                     "As twin.gp_error_with (held-out, learned observer), with the "
                     "identified model and a GP trained on it (" +
                         std::to_string(tr_id.samples.size()) + " steady states)." +
                         err_note + Fmt(id_with.tau) + " N."});
}

// f_hat at the tip of segment 3 along a log.
Eigen::MatrixXd TipForces(const Model& nominal, const TwinLog& log, const EstimateLog& est) {
  CartesianForceMapper mapper(nominal);
  Eigen::MatrixXd f(log.t.size(), 3);
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    f.row(k) = mapper.Map(log.q.row(k).transpose(), est.tau_hat.row(k).transpose(), 2, 1.0).force.transpose();
  }
  return f;
}

// Experiment 1, the table edge (twin.table.*): DIR/twin/table_*.csv, DIR/figures/twin_fig5.png.
void AppendTableClaims(const Model& nominal, const std::shared_ptr<learning::MultiOutputGp>& gp,
                       const TwinRuns& r, const std::filesystem::path& data,
                       const std::filesystem::path& figures, std::vector<Claim>* claims) {
  const TwinLog &t50 = r.table50(), &t75 = r.table75();
  const EstimateLog e50 = RunLearned(nominal, gp, t50), e75 = RunLearned(nominal, gp, t75);
  const Eigen::MatrixXd f50 = TipForces(nominal, t50, e50), f75 = TipForces(nominal, t75, e75);
  WriteSeries(data / "table_50kPa.csv", t50, e50, f50);
  WriteSeries(data / "table_75kPa.csv", t75, e75, f75);
  PlotFig5(figures / "twin_fig5.png", data / "table_50kPa.csv", data / "table_75kPa.csv");
  const Eigen::Index k50 = t50.t.size() - 1, k75 = t75.t.size() - 1;
  const Eigen::Vector3d fa = MeanRows(f50, RowAt(t50.t, t50.t[k50] - kSettleWindow), k50);
  const Eigen::Vector3d fb = MeanRows(f75, RowAt(t75.t, t75.t[k75] - kSettleWindow), k75);
  const Eigen::Vector3d true50 = t50.f_ext.row(k50).transpose(), true75 = t75.f_ext.row(k75).transpose();
  const Eigen::Vector3d dir = fb.normalized();
  const std::string geo = " Edge along x through " + FmtVec(r.table.edge_point) +
                          " m (radius 5 mm, penalty 2000 N/m), placed from the truth's "
                          "static equilibria at 50/75 kPa; f_hat at the tip of segment 3, "
                          "mean of the last second of a 20 s run (ramp at 1 s).";
  claims->push_back({"twin.table.force_no_contact", "converges to ~0 (Fig. 5)", fa.norm(), "N",
                     "50 kPa, no contact (true ||f_ext|| = " + Fmt(true50.norm()) + " N); f_hat = " +
                         FmtVec(fa) + " N." + geo});
  claims->push_back({"twin.table.force_contact", "clearly non-zero (Fig. 5)", fb.norm(), "N",
                     "75 kPa, edge contact: f_hat = " + FmtVec(fb) + " N, true f_ext = " +
                         FmtVec(true75) + " N at " + FmtVec(t75.p_ext.row(k75).transpose()) + " m." + geo});
  claims->push_back({"twin.table.direction", "-y (paper)", dir.y(), "1",
                     "y component of the unit direction of f_hat with contact: " + FmtVec(dir) +
                         "; cosine with the true force direction " +
                         Fmt(dir.dot(true75.normalized())) +
                         ". Sign: chamber 2 (+y side, robot_model.h) lengthens the +y side, "
                         "so with T as printed (docs/model.md, Sign conventions) the arm bends toward -y and "
                         "the edge on that side pushes toward +y; the paper's -y is the same "
                         "physics in its mirrored frame convention."});
}

// Experiment 2, the pole (twin.pole.*): DIR/twin/pole_set*.csv, DIR/figures/twin_fig8_set*.png.
// Scored from the library estimator's own events on the evaluation pole sets (TwinPoleSet),
// its covariance calibrated on the contact-free calibration run only.
void AppendPoleClaims(const Model& nominal, const std::shared_ptr<learning::MultiOutputGp>& gp,
                      const TwinRuns& r, const std::filesystem::path& data,
                      const std::filesystem::path& figures, std::vector<Claim>* claims) {
  const TwinProtocolOptions& po = r.po;
  EstimatorOptions eo = PoleEstimatorOptions(gp);
  CovarianceCalibrationOptions co;
  co.motion_term = false;  // a log of holds: the covariance at rest, as the detect group's
  const TwinLog& cl = r.calib_log();
  const CovarianceCalibration cal = CalibrateEstimatorCovariance(nominal, eo, cl.t, cl.q, cl.u, co);
  eo.covariance = cal.model;
  PoleStats ps;
  std::string sets;
  for (size_t s = 0; s < r.poles.size(); ++s) {
    const TwinLog& log = r.pole_log(s);
    const PoleRun run = RunPoleEstimator(nominal, eo, log);
    ScorePoleSet(log, r.poles[s], run, &ps);
    EstimateLog est;
    est.tau_hat = run.tau_hat;
    const std::string name = "pole_set" + std::to_string(s);
    WriteSeries(data / (name + ".csv"), log, est, LocalisedForces(nominal, log, run));
    PlotFig8(figures / ("twin_fig8_set" + std::to_string(s) + ".png"), data / (name + ".csv"),
             r.poles[s].events);
    sets += (sets.empty() ? "" : ", ") + std::to_string(r.pole_sets[s]);
  }
  const Evaluation& e = ps.total;
  const std::string pole_note =
      std::to_string(r.poles.size()) + " evaluation pole set(s) (sets " + sets + ", drawn after "
      "every rule below was designed; the former sets 0, 1 are tuning sets) of 12 pushes "
      "(segments 1..3, twice toward (+x,+y), twice toward (+x,-y)), pole r = 1 cm, horizontal, "
      "indenting " + Fmt(po.pole_indentation * 1e3) + " mm past first touch, " + Fmt(po.pole_hold) +
      " s hold, " + Fmt(po.pole_gap) + " s gaps, 2000 N/m; first push at 0.405 s while tau_hat "
      "is still converging. Estimator (estimator.h, as softdob_estimate): the learned observer, "
      "its covariance calibrated on a separate contact-free run only (" +
      std::to_string(r.calib_holds) + " random-pressure holds of 24 s, seed " +
      std::to_string(1000 + r.seed) + ", " + std::to_string(cal.windows) + " hold windows, kappa " +
      Fmt(cal.model.gp_variance_scale) + "), the chi-square detector at alpha = 1 %, each event "
      "localised when it ends from its settled contact load (the observer inverted, averaged "
      "over [t_start + 0.5 D, t_start + 0.9 D], D = t_peak - t_start, against its pre-contact "
      "baseline) by the contact inference (docs/contact.md: normal force, friction prior 0.3, "
      "90 % credible set, no model-error inflation: the CLI's defaults). "
      "Scored by EvaluateEvents (evaluation.h, the held-out protocol's rule): " +
      std::to_string(e.detected) + "/" + std::to_string(ps.pushes) + " pushes detected, " +
      std::to_string(e.masked) + " masked (covered only by an earlier event: not detected), " +
      std::to_string(e.contacts - e.detected - e.masked) + " missed, " +
      std::to_string(ps.untouched) + " never touched; " + std::to_string(e.false_events) +
      " false and " + std::to_string(e.extra_events) + " extra events; right segment " +
      std::to_string(e.segment_hits) + "/" + std::to_string(e.localised) + " detected (" +
      std::to_string(e.ambiguous) + " ambiguous), median delay " + Fmt(Median(e.delays)) +
      " s. The truth matches and scores only.";
  claims->push_back({"twin.pole.detection_rate", "100 %", ps.pushes ? double(e.detected) / ps.pushes : 0.0,
                     "1", "Detected pushes / pushes. " + pole_note});
  claims->push_back({"twin.pole.false_alarms", "(not reported)", double(e.false_events), "1",
                     "Events overlapping no push's [t_on - 0.2 s, t_off + 0.2 s]. " + pole_note});
  const std::string align_note =
      "Per detected push, the cosine between the localised force (the contact inference's "
      "point and force on the event's settled load) and the TRUE force averaged over the same "
      "plateau window (pushes with true ||f|| >= 0.05 N there); the paper's values are over its "
      "contact samples, so they are descriptive here. The cosine with the push direction (the paper's (1, +-1, 0) / sqrt 2) over every "
      "detected push: (+x,+y) " + Fmt(Mean(ps.push_pos)) + " +- " + Fmt(Std(ps.push_pos)) +
      " (" + std::to_string(ps.push_pos.size()) + "), (+x,-y) " + Fmt(Mean(ps.push_neg)) +
      " +- " + Fmt(Std(ps.push_neg)) + " (" + std::to_string(ps.push_neg.size()) + "). ";
  claims->push_back({"twin.pole.alignment_pos.mean", "0.95", Mean(ps.align_pos), "1",
                     align_note + std::to_string(ps.align_pos.size()) + " pushes, (+x,+y). " + pole_note});
  claims->push_back({"twin.pole.alignment_pos.std", "0.12", Std(ps.align_pos), "1",
                     align_note + "(+x,+y). " + pole_note});
  claims->push_back({"twin.pole.alignment_neg.mean", "0.92", Mean(ps.align_neg), "1",
                     align_note + std::to_string(ps.align_neg.size()) + " pushes, (+x,-y). " + pole_note});
  claims->push_back({"twin.pole.alignment_neg.std", "0.08", Std(ps.align_neg), "1",
                     align_note + "(+x,-y). " + pole_note});
}

// theorem3.variance_ratio.
void AppendTheorem3Claim(bool quick, std::vector<Claim>* claims) {
  const double duration = quick ? 200.0 : 1000.0;
  const Theorem3Result t3 = Theorem3OnPaperRobot(duration);
  const double expected = t3.expected, var = t3.variance.mean();
  claims->push_back({"theorem3.variance_ratio", "Var(tau_hat) -> gamma sigma^2 / 2 (Theorem 3)", t3.ratio, "1",
                     "Model (13) on the paper's simulation robot with white noise of intensity "
                     "sigma^2 = 0.01 N^2 s, Euler-Maruyama h = 2 ms, " + Fmt(duration) +
                         " s, learned observer gamma = 10 with Psi_hat = Psi; mean over the 6 "
                         "outputs of the empirical variance (" + Fmt(var) + " N^2) over gamma "
                         "sigma^2 / 2 = " + Fmt(expected) + " N^2. The exact-hold step's discrete "
                         "variance differs from it by O((gamma h)^2) = 4e-4."});
}

std::vector<Claim> TwinClaims(const Context& ctx) {
  std::vector<Claim> claims;
  const std::filesystem::path out(ctx.out);
  const std::filesystem::path data = out / "twin", figures = out / "figures";
  std::filesystem::create_directories(data);
  std::filesystem::create_directories(figures);

  // The twin's experiments, all simulated in parallel.
  const Twin twin = MakeTwin(TwinOptions());
  const Model& nominal = twin.nominal;
  TwinRuns runs = MakeTwinRuns(twin, ctx.quick, ctx.seed);
  if (!SimulateTwinRuns(twin, ctx.threads, data, &runs, &claims)) return claims;

  // Psi_hat by Algorithm 1 over the training log.
  const TrainedGp trained = TrainGp(nominal, runs.train_log(), data);
  if (!trained.gp) {
    claims.push_back({"twin.training_failed", "", static_cast<double>(trained.tr.samples.size()), "1",
                      "fewer than 2 steady states"});
    return claims;
  }
  AppendGpErrorClaims(nominal, runs, trained, &claims);

  // Issue 6: the same pipeline on an identified model.
  const IdentifiedTwin identified = IdentifyTwin(nominal, runs.train_log(), ctx.threads, data);
  AppendIdentificationClaims(nominal, identified, &claims);
  AppendIdentifiedGpClaims(identified.ir.model, runs, &claims);

  // The paper's two contact experiments with the learned observer, and Theorem 3.
  AppendTableClaims(nominal, trained.gp, runs, data, figures, &claims);
  AppendPoleClaims(nominal, trained.gp, runs, data, figures, &claims);
  AppendTheorem3Claim(ctx.quick, &claims);
  return claims;
}

}  // namespace

SOFTDOB_REGISTER_CLAIMS(twin, TwinClaims);

}  // namespace softdob::reproduce
