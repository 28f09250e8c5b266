// The heldout.* claims: both MuJoCo twins (data/models/paper_arm.yaml, soft_arm.yaml;
// problems/mujoco_twin.h) through the held-out evaluation protocol
// (problems/mujoco_protocol.h, docs/evaluation.md), scored only from what the CLI writes.
//
// Per arm, once: the twin writes the training log (the paper's 9 holds), the richer
// protocol's training log (9 + K random holds of the training seed) and the calibration
// log; softdob_learn_psi runs Algorithm 1 on each training log of the curve. Then per
// evaluation seed (EvaluationSeeds(): all three in the full run, the first with --quick):
// the twin writes the evaluation runs; softdob_estimate runs each with the nominal observer
// (eq. 11), the learned one (eq. 14) with the richer protocol's GP (what README tells a user
// to train), and the momentum observer, each calibrated on the calibration log; the paper's
// 9 holds' GP runs on the holds (the gp_error claims). The events.csv and estimate.csv it
// writes are matched to the twin's true contacts (estimation/evaluation.h). A claim is the
// mean over the seeds, its per-seed values in results.json. No truth timing reaches the
// estimator or the scoring of a localisation; no flag was chosen on these seeds.

#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "benchmarks/reproduce/claim_util.h"
#include "benchmarks/reproduce/claims.h"
#include "estimation/evaluation.h"
#include "estimation/learned_observer.h"
#include "learning/gp_io.h"
#include "problems/csv_table.h"
#include "problems/internal/gnuplot.h"
#include "problems/model_io.h"
#include "problems/mujoco_protocol.h"
#include "problems/mujoco_twin.h"

namespace softdob::reproduce {
namespace {

namespace fs = std::filesystem;

// An arm and the CLI flags it is run with (chosen from the arm's units and time scales
// before any evaluation run, never changed after looking at one).
struct Arm {
  std::string name;
  double gamma0;                          // [1/s] both observers
  std::vector<std::string> learn_flags;   // softdob_learn_psi
  std::vector<std::string> common_flags;  // softdob_estimate, both observers
};

std::vector<Arm> Arms() {
  return {
      // The paper's gamma0 and the demo's Algorithm 1 settings (README, the demo). The u
      // tolerances and the localiser's covariance are those the bands were measured with
      // (issue 22 made the CLI's u tolerances 1e-3 of u's range; the localiser's is pinned too).
      {"paper_arm", 0.5,
       {"--eps=3e-3", "--filter=0.5", "--dwell=8", "--gp_input=u", "--u_tol=1"},
       {"--calibration_u_tolerance=1", "--localise_covariance=noise"}},
      // Torques in N m: input tolerances and the GP's input scale in N m (the defaults were
      // sized for Pa until issue 22); gamma0 = 2 for an arm that settles in about a second.
      {"soft_arm", 2.0,
       {"--eps=3e-3", "--filter=0.5", "--dwell=4", "--gp_input=u", "--u_tol=1e-4",
        "--gp_u_scale=10"},
       {"--calibration_u_tolerance=1e-4", "--gp_u_scale=10", "--localise_covariance=noise"}},
      // The third arm (data/models/mini_arm.yaml), added before the change-point detector
      // was designed and never used to design a rule: chambers in Pa as the paper's arm
      // (its u tolerances), an arm that settles in about a second as the soft arm (its
      // gamma0 and dwell).
      {"mini_arm", 2.0,
       {"--eps=3e-3", "--filter=0.5", "--dwell=4", "--gp_input=u", "--u_tol=1"},
       {"--calibration_u_tolerance=1", "--localise_covariance=noise"}},
  };
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a softdob job; on failure throws with the tail of its output.
void RunJob(const std::string& bin, const std::vector<std::string>& args, const fs::path& log) {
  std::string cmd = Quote(bin);
  for (const std::string& a : args) cmd += " " + Quote(a);
  cmd += " > " + Quote(log.string()) + " 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    std::string tail = text.str();
    if (tail.size() > 2000) tail = tail.substr(tail.size() - 2000);
    throw std::runtime_error("heldout: failed: " + cmd + "\n" + tail);
  }
}

// Algorithm 1 on `log`: softdob_learn_psi with the arm's flags, gp.yaml into `out`.
void RunLearnPsi(const Arm& arm, const fs::path& dir, const fs::path& log, const fs::path& out,
                 const fs::path& job_log) {
  std::vector<std::string> learn = {"--model=" + (dir / "model.yaml").string(), "--log=" + log.string(),
                                    "--out=" + out.string(), "--gamma0=" + std::to_string(arm.gamma0)};
  learn.insert(learn.end(), arm.learn_flags.begin(), arm.learn_flags.end());
  RunJob(SOFTDOB_LEARN_PSI_BIN, learn, job_log);
}

// softdob_estimate's flags for the learned observer with the GP of gp_file (and the input
// the arm's Algorithm 1 trained it on).
std::vector<std::string> LearnedFlags(const Arm& arm, const fs::path& gp_file) {
  std::vector<std::string> flags = {"--observer=learned", "--gp=" + gp_file.string()};
  for (const std::string& f : arm.learn_flags) {
    if (f.rfind("--gp_input", 0) == 0) flags.push_back(f);
  }
  return flags;
}

const std::vector<std::string> kContactRuns = {"pushes", "pole", "table_contact"};
const std::vector<std::string> kFreeRuns = {"holds", "motion", "table_no_contact", "fast_motion"};

// The learned observer's and the nominal observer's estimate runs of one arm.
struct Config {
  std::string name;  // "nominal", "learned", "learned_paper", "momentum"
  std::vector<std::string> flags;
  bool all_runs = true;  // false: the contact-free holds run only
};

// softdob_estimate on run `r` of an evaluation seed's folder in configuration c, into
// SEED_DIR/est_C_R; the covariance either calibrated (--calibration_log) or read
// (--covariance). The model is the arm's (the same file in every folder).
void RunEstimate(const Arm& arm, const fs::path& dir, const Config& c, const std::string& r,
                 const std::string& covariance_flag, bool plot) {
  std::vector<std::string> args = {
      "--model=" + (dir / "model.yaml").string(), "--log=" + (dir / (r + "_log.csv")).string(),
      "--out=" + (dir / ("est_" + c.name + "_" + r)).string(),
      "--gamma0=" + std::to_string(arm.gamma0), "--point=3:1",
      plot ? "--plots=true" : "--plots=false", covariance_flag};
  args.insert(args.end(), c.flags.begin(), c.flags.end());
  args.insert(args.end(), arm.common_flags.begin(), arm.common_flags.end());
  // The sensitivity map on the contact runs (the detection_rate_above_level claims).
  if (std::find(kContactRuns.begin(), kContactRuns.end(), r) != kContactRuns.end()) {
    args.push_back("--sensitivity=true");
    args.push_back("--sensitivity_interval=2");
    args.push_back("--sensitivity_cells=10");
  }
  RunJob(SOFTDOB_ESTIMATE_BIN, args, dir / ("est_" + c.name + "_" + r + ".log"));
}

// Every configuration on every run of one evaluation seed's folder; the covariance
// calibrated once per configuration on the arm's calibration log (on the holds run's
// job) and reused.
void RunEstimates(const Arm& arm, const fs::path& arm_dir, const fs::path& dir, const Context& ctx,
                  const std::vector<Config>& configs) {
  for (const Config& c : configs) {
    RunEstimate(arm, dir, c, "holds",
                "--calibration_log=" + (arm_dir / "calibration_log.csv").string(), false);
  }
  std::vector<std::pair<Config, std::string>> jobs;
  for (const Config& c : configs) {
    if (!c.all_runs) continue;
    for (const auto& runs : {kContactRuns, kFreeRuns}) {
      for (const std::string& r : runs) {
        if (r != "holds") jobs.push_back({c, r});
      }
    }
  }
  ParallelFor(static_cast<int>(jobs.size()), ctx.threads, [&](int i) {
    const auto& [c, r] = jobs[i];
    // One plot per seed (the learned observer on the pushes: README's held-out figures).
    RunEstimate(arm, dir, c, r,
                "--covariance=" + (dir / ("est_" + c.name + "_holds") / "covariance.json").string(),
                c.name == "learned" && r == "pushes");
  });
}

// The contact inference's relative model error kappa of each configuration, calibrated on
// the pushes of the tuning seed 505 (never an evaluation seed) at their TRUE points
// (softdob_estimate --contacts writes it: summary.json's contacts.contact_calibration), then
// passed to every evaluation run as --localise_model_error. Returns kappa per configuration.
std::vector<double> CalibrateContactModelErrors(const Arm& arm, const MujocoTwin& twin, const fs::path& arm_dir,
                                                MujocoProtocolOptions o, const Context& ctx,
                                                std::vector<Config>* configs) {
  o.eval_seed = 505;
  const fs::path dir = arm_dir / "tuning_505";
  EnsureWritableDir(dir.string());
  WriteMujocoExperiments(twin, o, {"pushes"}, dir.string(), ctx.threads);
  std::vector<double> kappa(configs->size(), 0.0);
  ParallelFor(static_cast<int>(configs->size()), ctx.threads, [&](int i) {
    const Config& c = (*configs)[i];
    if (!c.all_runs) return;
    RunEstimate(arm, dir, c, "pushes", "--calibration_log=" + (arm_dir / "calibration_log.csv").string(), false);
    std::ifstream in(dir / ("est_" + c.name + "_pushes") / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    kappa[i] = j.at("contacts").at("contact_calibration").at("kappa").get<double>();
  });
  for (size_t i = 0; i < configs->size(); ++i) {
    if ((*configs)[i].all_runs) (*configs)[i].flags.push_back("--localise_model_error=" + Fmt(kappa[i]));
  }
  return kappa;
}

// The protocol's scored windows (mujoco_protocol.h): motion after the first settle
// ("moving"), and the second half of every evaluation hold ("resting").
TimeWindows MovingWindows(const MujocoProtocolOptions& o) {
  return {{o.settle_time, o.settle_time + o.motion_duration + 1.0}};
}
TimeWindows RestingWindows(const MujocoProtocolOptions& o) {
  TimeWindows w;
  for (int k = 0; k < o.eval_holds; ++k) {
    const double start = o.settle_time + k * o.eval_hold_time;
    w.push_back({start + 0.5 * o.eval_hold_time, start + o.eval_hold_time});
  }
  return w;
}

struct Scores {
  Evaluation contacts;      // over the contact runs
  // True contacts whose force is at least the sensitivity map's worst-direction level at
  // their point and pre-contact posture, and how many of them were detected / masked.
  int above_level = 0, above_detected = 0, above_masked = 0;
  // Per closed event of the contact runs: the sample in_contact fell (the release's
  // decision) minus its t_end [s].
  std::vector<double> end_latencies;
  int free_events = 0;      // events on contact-free runs after the first settle
  double free_minutes = 0;  // their scored time
  // The same per contact-free run (kFreeRuns' order).
  std::vector<int> run_events;
  std::vector<double> run_minutes;
  SampleStats moving, resting, all_free;
};

// The map's worst-direction level for each contact: the map row at the last time at least
// 0.5 s before its onset (the posture it pushed) and the nearest point of its segment.
void ScoreAboveLevel(const CsvTable& map, const std::vector<TrueContact>& contacts, const Evaluation& e,
                     Scores* s) {
  const Eigen::VectorXd t = map.Column("t"), seg = map.Column("segment"), sp = map.Column("s"),
                        worst = map.Column("f_worst");
  for (size_t i = 0; i < contacts.size(); ++i) {
    const TrueContact& c = contacts[i];
    double t_map = -1.0;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      if (t[k] <= c.t_on - 0.5) t_map = t[k];
    }
    double level = std::numeric_limits<double>::infinity(), best = 2.0;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      if (t[k] != t_map || int(seg[k]) != c.segment) continue;
      if (std::abs(sp[k] - c.s) < best) {
        best = std::abs(sp[k] - c.s);
        level = worst[k];
      }
    }
    if (!(c.force.norm() >= level)) continue;
    ++s->above_level;
    s->above_detected += e.matches[i].status == MatchStatus::kDetected;
    s->above_masked += e.matches[i].status == MatchStatus::kMasked;
  }
}

// The release decisions' latency: for each event, the first sample after t_detect with
// in_contact = 0, minus t_end (events still open at the log's end are skipped).
void AddEndLatencies(const CsvTable& estimate, const std::vector<ScoredEvent>& events, std::vector<double>* out) {
  const Eigen::VectorXd t = estimate.Column("t"), on = estimate.Column("in_contact");
  for (const ScoredEvent& e : events) {
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      if (t[k] <= e.t_detect || on[k] != 0.0) continue;
      out->push_back(t[k] - e.t_end);
      break;
    }
  }
}

Scores ScoreConfig(const fs::path& dir, const std::string& config, const MujocoProtocolOptions& o,
                   const EvaluationOptions& eo) {
  Scores s;
  for (const std::string& r : kContactRuns) {
    const CsvTable truth = ReadCsv((dir / (r + "_log.csv")).string());
    const fs::path est = dir / ("est_" + config + "_" + r);
    Eigen::MatrixXd f(truth.rows(), 3);
    for (int a = 0; a < 3; ++a) f.col(a) = truth.Column("f_ext" + std::to_string(a));
    std::vector<ScoredEvent> events = ReadEvents((est / "events.csv").string());
    if (fs::exists(est / "posterior.csv")) ReadCredibleSets((est / "posterior.csv").string(), &events);
    const std::vector<TrueContact> contacts = ReadContacts((dir / (r + "_contacts.csv")).string());
    const Evaluation e = EvaluateEvents(contacts, events, truth.Column("t"), f, eo);
    Accumulate(e, &s.contacts);
    if (fs::exists(est / "sensitivity.csv")) ScoreAboveLevel(ReadCsv((est / "sensitivity.csv").string()), contacts, e, &s);
    AddEndLatencies(ReadCsv((est / "estimate.csv").string()), events, &s.end_latencies);
  }
  std::vector<bool> free_mask;
  for (const std::string& r : kFreeRuns) {
    const fs::path est = dir / ("est_" + config + "_" + r);
    int events = 0;
    for (const ScoredEvent& ev : ReadEvents((est / "events.csv").string())) {
      if (ev.t_start >= o.settle_time) ++events;
    }
    const CsvTable table = ReadCsv((est / "estimate.csv").string());
    const Eigen::VectorXd t = table.Column("t");
    const double minutes = (t[t.size() - 1] - o.settle_time) / 60.0;
    s.free_events += events;
    s.free_minutes += minutes;
    s.run_events.push_back(events);
    s.run_minutes.push_back(minutes);
    if (r == "motion") s.moving = EvaluateContactFree(table, MovingWindows(o));
    if (r == "holds") s.resting = EvaluateContactFree(table, RestingWindows(o));
  }
  return s;
}

// Issue 19's "never above 1.1 x without at any held-out posture": per contact-free hold of
// the evaluation run (its second half, as `resting`), the learned observer's mean tip-force
// error over the nominal one's (their estimate.csv tables); the largest ratio.
double WorstHoldRatio(const CsvTable& learned, const CsvTable& nominal, const MujocoProtocolOptions& o) {
  double worst = 0.0;
  for (const auto& window : RestingWindows(o)) {
    const double with = EvaluateContactFree(learned, {window}).mean_force_error;
    const double without = EvaluateContactFree(nominal, {window}).mean_force_error;
    if (without > 0.0) worst = std::max(worst, with / without);
  }
  return worst;
}

// ---- Issue 19's richer training protocol: the learning curve ------------------------
// The training log of the paper's 9 holds followed by the largest K of CurveHolds random
// holds (the training seed, never an evaluation input), simulated once; the log of a smaller
// K is its beginning, cut at settle_time + (9 + K) hold_time: the protocol's holds are one
// sequence (the same inputs, simulation and mocap noise up to there), so the cut is the log
// that K holds would have written. K = 64 was chosen on the tuning seed 303 (docs/evaluation.md)
// as the smallest of 16 / 64 whose every hold improved; never on the evaluation seed.
std::vector<int> CurveHolds(bool quick) {
  return quick ? std::vector<int>{16} : std::vector<int>{4, 8, 16, 32, 64};
}

struct CurvePoint {
  int random_holds = 0;  // K
  int samples = 0;       // Algorithm 1's steady states in the GP
  double error = 0.0;    // mean tip-force error at the evaluation holds [N]
  double ratio = 0.0;    // error / the nominal observer's
  double worst = 0.0;    // the largest per-hold ratio
  double coverage = 0.0; // median over evaluation holds of the median over outputs of the
                         // distance to the nearest training input, in length scales
};

// The rows of `in` with t <= t_end, written to `out` (same columns).
void CutLog(const fs::path& in, double t_end, const fs::path& out) {
  const CsvTable table = ReadCsv(in.string());
  const Eigen::VectorXd t = table.Column("t");
  Eigen::Index rows = 0;
  while (rows < t.size() && t[rows] <= t_end + 1e-9) ++rows;
  EnsureWritableDir(out.parent_path().string());
  WriteCsv(out.string(), table.columns, table.data.topRows(rows));
}

// The learned observer's correction for the GP of gp_file, with the input its record names.
std::unique_ptr<GpCorrection> LoadCorrection(const fs::path& gp_file, const Model& model) {
  learning::GpInputRecord record;
  auto gp = std::make_shared<learning::MultiOutputGp>(learning::LoadGp(gp_file.string(), -1, -1, &record));
  GpInputOptions inputs;
  ApplyGpInputRecord(record, gp_file.string(), model.nq(), model.nu(), false, false, &inputs);
  return std::make_unique<GpCorrection>(gp, model.nq(), model.nu(), inputs);
}

// Median over the evaluation holds (at 3/4 of each, the scored second half) of the median
// over outputs of GpCorrection::CalcCoverage: how far the evaluation postures are from what
// the GP has seen, in its own length scales.
double EvaluationCoverage(GpCorrection* correction, const CsvTable& holds, const MujocoProtocolOptions& o) {
  const Eigen::VectorXd t = holds.Column("t");
  const Eigen::MatrixXd Q = holds.Columns("q"), U = holds.Columns("u");
  std::vector<double> per_hold;
  Eigen::VectorXd r;
  for (int k = 0; k < o.eval_holds; ++k) {
    const Eigen::Index i = RowAt(t, o.settle_time + (k + 0.75) * o.eval_hold_time);
    correction->CalcCoverage(Q.row(i).transpose(), U.row(i).transpose(), &r);
    per_hold.push_back(Median(std::vector<double>(r.data(), r.data() + r.size())));
  }
  return Median(per_hold);
}

// The GP of Algorithm 1 on the first 9 + K holds of the richer training log RICH/training_log.csv
// (the training seed; K = 0: the paper's 9 holds, ARM_DIR/psi, trained by the caller).
// Seed-independent: every evaluation seed uses the same GPs.
fs::path TrainCurveGp(const Arm& arm, const fs::path& arm_dir, int K, const MujocoProtocolOptions& o) {
  if (K == 0) return arm_dir / "psi" / "gp.yaml";
  const fs::path rich = arm_dir / "rich";
  const fs::path k_dir = rich / ("holds_" + std::to_string(K));
  CutLog(rich / "training_log.csv", o.settle_time + (9 + K) * o.hold_time, k_dir / "training_log.csv");
  RunLearnPsi(arm, arm_dir, k_dir / "training_log.csv", k_dir / "psi", k_dir / "learn_psi.log");
  return k_dir / "psi" / "gp.yaml";
}

// How much of the GP's correction the learned observer applies at the evaluation holds: the
// mean over outputs and over the scored samples (the second half of every hold, every 10th
// sample) of the confidence gate g in [0, 1] (learned_observer.h, the CLI's default bounds;
// 0: the nominal observer, 1: the full GP mean).
double GateOpenFraction(GpCorrection* correction, const CsvTable& holds, const MujocoProtocolOptions& o) {
  const int nq = correction->nq();
  const Eigen::VectorXd t = holds.Column("t");
  const Eigen::MatrixXd Q = holds.Columns("q"), U = holds.Columns("u");
  const std::vector<bool> scored = WindowMask(t, RestingWindows(o));
  double sum = 0.0;
  int count = 0;
  Eigen::VectorXd mean, var;
  for (Eigen::Index i = 0; i < t.size(); i += 10) {
    if (!scored[i]) continue;
    correction->CalcWithVariance(Q.row(i).transpose(), U.row(i).transpose(), &mean, &var);
    for (int j = 0; j < nq; ++j) sum += correction->inputs().Gate(var[j], correction->gp().prior_variance(j));
    count += nq;
  }
  return count > 0 ? sum / count : 0.0;
}

// One point of the curve at one evaluation seed: the learned observer with the GP of
// gp_file on the seed's holds (its estimate reused when `estimate` exists: the main learned
// runs), against the nominal observer's.
CurvePoint EvaluateCurvePoint(const Arm& arm, const fs::path& arm_dir, const fs::path& dir, int K,
                              const fs::path& gp_file, fs::path estimate, const Model& model,
                              const MujocoProtocolOptions& o, double* gate) {
  if (estimate.empty()) {
    const fs::path k_dir = dir / ("curve_" + std::to_string(K));
    std::vector<std::string> est = {"--model=" + (arm_dir / "model.yaml").string(),
                                    "--log=" + (dir / "holds_log.csv").string(),
                                    "--out=" + (k_dir / "est").string(),
                                    "--gamma0=" + std::to_string(arm.gamma0), "--point=3:1",
                                    "--plots=false",
                                    "--calibration_log=" + (arm_dir / "calibration_log.csv").string()};
    const std::vector<std::string> learned = LearnedFlags(arm, gp_file);
    est.insert(est.end(), learned.begin(), learned.end());
    est.insert(est.end(), arm.common_flags.begin(), arm.common_flags.end());
    EnsureWritableDir(k_dir.string());
    RunJob(SOFTDOB_ESTIMATE_BIN, est, k_dir / "estimate.log");
    estimate = k_dir / "est" / "estimate.csv";
  }
  const CsvTable holds = ReadCsv((dir / "holds_log.csv").string());
  const CsvTable learned = ReadCsv(estimate.string());
  const CsvTable nominal = ReadCsv((dir / "est_nominal_holds" / "estimate.csv").string());
  const std::unique_ptr<GpCorrection> correction = LoadCorrection(gp_file, model);
  CurvePoint c;
  c.random_holds = K;
  c.error = EvaluateContactFree(learned, RestingWindows(o)).mean_force_error;
  c.ratio = c.error / EvaluateContactFree(nominal, RestingWindows(o)).mean_force_error;
  c.worst = WorstHoldRatio(learned, nominal, o);
  c.samples = correction->gp().num_samples();
  c.coverage = EvaluationCoverage(correction.get(), holds, o);
  *gate = GateOpenFraction(correction.get(), holds, o);
  return c;
}

// README's "how much training for which improvement": per arm, the error ratio (mean and
// worst hold) and the coverage against the number of training holds (9 + K).
void PlotTrainingCurve(const std::string& arm, const fs::path& csv, const fs::path& figures) {
  std::filesystem::create_directories(figures);
  const fs::path png = figures / ("heldout_" + arm + "_training_curve.png");
  const std::string f = "'" + csv.string() + "'";
  std::ostringstream s;
  s << GnuplotHeader(png.string(), 1000, 800) << "set termoption noenhanced\n"
    << "set multiplot layout 2,1 title '" << arm
    << ": the paper''s 9 holds plus K random holds; held-out holds, mean over the seeds'\n"
    << "set datafile separator ','\nset key autotitle columnhead\nset logscale x 2\n"
    << "set xrange [7:100]\nset xlabel 'training holds (9 + K)'\nset grid\n"
    << "set ylabel 'tip-force error, learned / nominal'\nset yrange [0:*]\nset key top right\n"
    << "plot " << f << " using ($1+9):4 with linespoints lw 2 pt 7 title 'mean over the held-out holds', "
    << f << " using ($1+9):5 with linespoints lw 2 pt 5 dt 2 title 'worst held-out hold', "
    << "1 with lines lc rgb 'black' dt 3 title 'nominal observer (1)', "
    << "0.5 with lines lc rgb '#c00000' dt 4 title 'goal (0.5)'\n"
    << "set ylabel 'distance to the training data [length scales]'\nset yrange [0:*]\n"
    << "plot " << f << " using ($1+9):6 with linespoints lw 2 pt 7 title "
    << "'held-out holds: median distance to the nearest training input', "
    << "1.7 with lines lc rgb '#c00000' dt 4 title 'gate closed beyond ~1.7'\n"
    << "unset multiplot\n";
  RunGnuplot(png.string(), s.str());
}

// Issue 19's in-sample measure (the paper's: 1.27 -> 0.07 N): the nominal and the learned
// observer (with their calibrated covariance files) on the training log itself, the mean
// tip-force error over the second half of each of its 9 holds, nominal over learned.
double InSampleReduction(const Arm& arm, const fs::path& dir, const fs::path& cov_dir,
                         const MujocoProtocolOptions& o, double* with, double* without) {
  TimeWindows holds;
  for (int k = 0; k < 9; ++k) {
    const double start = o.settle_time + k * o.hold_time;
    holds.push_back({start + 0.5 * o.hold_time, start + o.hold_time});
  }
  for (const bool learned : {false, true}) {
    const fs::path out = dir / (learned ? "est_learned_training" : "est_nominal_training");
    std::vector<std::string> args = {"--model=" + (dir / "model.yaml").string(),
                                     "--log=" + (dir / "training_log.csv").string(),
                                     "--out=" + out.string(), "--gamma0=" + std::to_string(arm.gamma0),
                                     "--point=3:1", "--plots=false",
                                     "--covariance=" + (cov_dir / (learned ? "est_learned_paper_holds" : "est_nominal_holds") /
                                                        "covariance.json").string()};
    const std::vector<std::string> observer =
        learned ? LearnedFlags(arm, dir / "psi" / "gp.yaml") : std::vector<std::string>{"--observer=constant"};
    args.insert(args.end(), observer.begin(), observer.end());
    args.insert(args.end(), arm.common_flags.begin(), arm.common_flags.end());
    RunJob(SOFTDOB_ESTIMATE_BIN, args, out.string() + ".log");
    const double e = EvaluateContactFree(ReadCsv((out / "estimate.csv").string()), holds).mean_force_error;
    *(learned ? with : without) = e;
  }
  return *without / *with;
}

// The contact inference's claims of one configuration (contact_inference.h, evaluation.h).
void AddInferenceClaims(const std::string& p, const std::string& base, const Evaluation& e,
                        std::vector<Claim>* out) {
  const double n = std::max(1, e.set_scored);
  int within = 0;
  for (double r : e.force_ratios) within += r >= 0.67 && r <= 1.5;
  const std::string over = std::to_string(e.set_scored) + " localised detections";
  out->push_back({p + "force_ratio_within", "(not in the paper)",
                  e.force_ratios.empty() ? 0.0 : double(within) / e.force_ratios.size(), "1",
                  base + ": share of the " + std::to_string(e.force_ratios.size()) +
                      " force-scored detections with ||f|| / ||f_true|| in [0.67, 1.5] (f_true: the truth's mean over the event's plateau)."});
  out->push_back({p + "set_coverage", "(not in the paper)", e.covered / n, "1",
                  base + ": share of the " + over + " whose true arc point lies in the reported 90 % credible set."});
  out->push_back({p + "set_width_median", "(not in the paper)", e.set_widths.empty() ? 0.0 : Median(e.set_widths),
                  "segment lengths", base + ": median total length of the 90 % credible set over " + over + "."});
  out->push_back({p + "one_segment_share", "(not in the paper)", e.one_segment / n, "1",
                  base + ": share of the " + over + " whose credible set lies in one segment."});
  out->push_back({p + "one_segment_accuracy", "(not in the paper)",
                  e.one_segment > 0 ? double(e.one_segment_hits) / e.one_segment : 0.0, "1",
                  base + ": right segment over the " + std::to_string(e.one_segment) + " one-segment credible sets."});
  out->push_back({p + "flagged_share", "(not in the paper)", e.flagged / n, "1",
                  base + ": share of the " + over + " flagged ambiguous (the set touches several segments, is wider "
                         "than 0.25 segment lengths, or its forces differ by more than 1.5x)."});
  out->push_back({p + "unflagged_over_3x", "(not in the paper)", double(e.unflagged_over_3x), "count",
                  base + ": force-scored detections NOT flagged ambiguous whose force is above 3x the true one."});
}

// The event-level claims of one configuration; infix "" (the learned observer, the full
// pipeline) or ".nominal".
void AddEventClaims(const std::string& arm, const std::string& infix, const std::string& how,
                    const Scores& s, std::vector<Claim>* out) {
  const Evaluation& e = s.contacts;
  const std::string p = "heldout." + arm + infix + ".";
  const std::string base = how + " " + std::to_string(e.contacts) + " true contacts (pushes, pole, table) ";
  std::vector<double> abs_dur;
  for (double d : e.duration_errors) abs_dur.push_back(std::abs(d));
  const double minutes = s.free_minutes;
  const double fa = (s.moving.above_on + s.resting.above_on) /
                    std::max(1.0, double(s.moving.samples + s.resting.samples));
  out->push_back({p + "detection_rate", "(the paper: 100 % of 12 pole pushes)",
                  e.detection_rate, "1", base + ": a contact is detected when an event of events.csv starts in it (estimation/evaluation.h)."});
  out->push_back({p + "detection_rate_above_level", "(not in the paper)",
                  s.above_level > 0 ? double(s.above_detected) / s.above_level : 0.0, "1",
                  base + ": detected over the " + std::to_string(s.above_level) +
                      " whose true force is at least the sensitivity map's worst-direction level at their point "
                      "(softdob_estimate --sensitivity: probability 0.95 within 0.8 s, at the posture 0.5 s before "
                      "the onset); " + std::to_string(s.above_masked) + " of them masked."});
  out->push_back({p + "above_level_share", "(not in the paper)",
                  e.contacts > 0 ? double(s.above_level) / e.contacts : 0.0, "1",
                  base + ": the share whose force is at least the map's level."});
  out->push_back({p + "end_latency_s", "(not in the paper)", s.end_latencies.empty() ? 0.0 : Median(s.end_latencies), "s",
                  how + " median time from an event's end (t_end, the release the detector dates) to the sample its "
                        "in_contact falls, over " + std::to_string(s.end_latencies.size()) + " events of the contact runs."});
  out->push_back({p + "masked_contacts", "(not in the paper)", double(e.masked), "count",
                  base + ": contacts inside an event that began before them."});
  out->push_back({p + "delay_s", "(not in the paper)", Median(e.delays), "s",
                  base + ": median t_detect - true onset over " + std::to_string(e.delays.size()) + " detected contacts."});
  out->push_back({p + "duration_error_s", "(not in the paper)", Median(abs_dur), "s",
                  base + ": median |event end - true release|."});
  out->push_back({p + "false_events_per_min", "(not in the paper)", minutes > 0 ? s.free_events / minutes : 0.0, "1/min",
                  how + " " + std::to_string(s.free_events) + " events on " + Fmt(minutes) +
                      " min of contact-free runs (random holds, random motion, the untouched table) after the first settle."});
  for (size_t i = 0; i < kFreeRuns.size(); ++i) {
    out->push_back({p + "false_events_per_min_" + kFreeRuns[i], "(not in the paper)",
                    s.run_minutes[i] > 0 ? s.run_events[i] / s.run_minutes[i] : 0.0, "1/min",
                    how + " " + std::to_string(s.run_events[i]) + " events on " + Fmt(s.run_minutes[i]) +
                        " min of the contact-free run '" + kFreeRuns[i] + "' after the first settle" +
                        (kFreeRuns[i] == "fast_motion" ? " (random steps and ramps twice as fast as any calibration "
                                                         "or tuning motion)." : ".")});
  }
  out->push_back({p + "free_time_in_events_share", "(not in the paper)", e.free_share_in_events, "1",
                  base + ": the share of the contact runs' contact-free time (outside every true contact) that lies "
                         "inside an event (" + Fmt(e.free_seconds_in_events) + " of " + Fmt(e.free_seconds) + " s)."});
  out->push_back({p + "false_alarm_rate", "(not in the paper; the nominal --false_alarm_rate is 0.01)", fa, "1",
                  how + " fraction of contact-free samples with the statistic above the detector's ON threshold (random motion after the first settle, and the second half of every random hold)."});
  out->push_back({p + "nees_moving", "(not in the paper; chi-square mean nq)", s.moving.nees, "1",
                  how + " mean tau_hat^T Sigma^-1 tau_hat over " + std::to_string(s.moving.samples) +
                      " samples of contact-free random motion; nq = " + std::to_string(s.moving.nq) + "."});
  out->push_back({p + "nees_resting", "(not in the paper; chi-square mean nq)", s.resting.nees, "1",
                  how + " the same over the second half of " + std::to_string(s.resting.samples / 1) +
                      " samples of random holds; nq = " + std::to_string(s.resting.nq) + "."});
  out->push_back({p + "segment_accuracy", "(not in the paper)", e.segment_accuracy, "1",
                  base + ": localised segment (events.csv: the contact inference on the event's settled load) equal to the true one, over " +
                      std::to_string(e.localised) + " localised detections."});
  out->push_back({p + "arc_error", "(not in the paper)", Median(e.arc_errors), "segment lengths",
                  base + ": median |arc position (segment - 1 + s) localised - true|."});
  out->push_back({p + "force_ratio_median", "(not in the paper)", Median(e.force_ratios), "1",
                  base + ": median ||f at the localised point|| / ||true force averaged over the event's plateau|| (true force >= min_true_force), over " +
                      std::to_string(e.force_ratios.size()) + "."});
  out->push_back({p + "direction_cosine_median", "(not in the paper)", Median(e.direction_cosines), "1",
                  base + ": median cosine between the localised force and the true one (mean over the plateau)."});
  AddInferenceClaims(p, base, e, out);
}

// The contact-free evaluation runs and the contact runs, written per evaluation seed.
const std::vector<std::string> kEvaluationRuns = {"holds", "motion", "pushes", "pole",
                                                  "table_no_contact", "table_contact", "fast_motion"};

// The seed-independent part of an arm: its folder, model and protocol, the GPs of the
// training curve (K = 0 first: the paper's 9 holds; the last: the richer protocol's) and
// the configurations softdob_estimate runs.
struct ArmSetup {
  fs::path dir;
  MujocoProtocolOptions o;
  std::vector<int> curve_holds;
  std::vector<fs::path> curve_gps;
  std::vector<Config> configs;
};

// What one evaluation seed gives: its claims (the same ids in the same order for every
// seed), its points of the training curve and their gates.
struct SeedResult {
  std::vector<Claim> claims;
  std::vector<CurvePoint> curve;
  std::vector<double> gates;
};

// The training curve at one seed; the main runs' estimates are reused for K = 0 (the
// learned_paper configuration) and the largest K (the learned one).
void EvaluateCurve(const Arm& arm, const ArmSetup& a, const fs::path& dir, const Model& model,
                   const MujocoProtocolOptions& o, const Context& ctx, SeedResult* r) {
  const size_t n = a.curve_holds.size();
  r->curve.resize(n);
  r->gates.resize(n);
  ParallelFor(static_cast<int>(n), ctx.threads, [&](int i) {
    fs::path reuse;
    if (i == 0) reuse = dir / "est_learned_paper_holds" / "estimate.csv";
    if (i + 1 == static_cast<int>(n)) reuse = dir / "est_learned_holds" / "estimate.csv";
    r->curve[i] = EvaluateCurvePoint(arm, a.dir, dir, a.curve_holds[i], a.curve_gps[i], reuse, model,
                                     o, &r->gates[i]);
  });
}

// The GP claims of one seed: the paper's 9 holds, the richer protocol, coverage and gates.
void AddGpClaims(const std::string& arm, const SeedResult& r, const Scores& nominal,
                 const MujocoProtocolOptions& o, std::vector<Claim>* claims) {
  const CurvePoint& paper = r.curve.front();
  const CurvePoint& rich = r.curve.back();
  const std::string p = "heldout." + arm + ".";
  const std::string rich_how = "the GP of Algorithm 1 trained on the paper's 9 holds plus " +
                               std::to_string(rich.random_holds) + " random holds (training seed; " +
                               std::to_string(rich.samples) + " steady states)";
  claims->push_back({p + "gp_error_without", "1.27 N (paper, in-sample)", nominal.resting.mean_force_error, "N",
                     "Mean ||f_hat|| at the tip (--point=3:1) over the second half of " + std::to_string(o.eval_holds) +
                         " contact-free random holds (evaluation seed), nominal observer."});
  claims->push_back({p + "gp_error_with", "0.07 N (paper, in-sample)", paper.error, "N",
                     "The same with the GP of Algorithm 1 trained on the paper's 9 holds (training seed)."});
  claims->push_back({p + "gp_error_ratio", "(not in the paper)", paper.ratio, "1",
                     "gp_error_with / gp_error_without: the GP of the paper's 9 training holds, confidence-gated "
                     "(softdob_estimate's default, learned_observer.h), at the held-out holds. While "
                     "gp_gate_open_fraction is ~0 the learned observer IS the nominal one and this is 1 by construction."});
  claims->push_back({p + "gp_error_worst_hold_ratio", "(not in the paper)", paper.worst, "1",
                     "The largest per-hold ratio of the mean tip-force error, learned (9 holds) over nominal, over the "
                     "held-out holds (second half of each)."});
  claims->push_back({p + "gp_gate_open_fraction", "(not in the paper)", r.gates.front(), "1",
                     "Mean confidence gate g (0: the nominal observer, 1: the GP's full mean; learned_observer.h) over "
                     "outputs and the scored samples of the held-out holds, GP of the paper's 9 holds."});
  claims->push_back({p + "gp_error_ratio_rich", "(not in the paper)", rich.ratio, "1",
                     "The mean contact-free tip-force error at the held-out holds with " + rich_how +
                         " (the learned configuration of the event claims), over the nominal observer's (" +
                         Fmt(rich.error) + " N / " + Fmt(nominal.resting.mean_force_error) +
                         " N). The curve over K: DIR/heldout/" + arm + "/rich/curve.csv, figures/heldout_" + arm +
                         "_training_curve.png."});
  claims->push_back({p + "gp_error_worst_hold_ratio_rich", "(not in the paper)", rich.worst, "1",
                     "The largest per-hold ratio of the same, over the held-out holds."});
  claims->push_back({p + "gp_gate_open_fraction_rich", "(not in the paper)", r.gates.back(), "1",
                     "The mean gate as gp_gate_open_fraction, for " + rich_how + "."});
  claims->push_back({p + "gp_coverage", "(not in the paper)", paper.coverage, "length scales",
                     "How far the held-out holds are from the training data of the paper's 9 holds: the median over "
                     "holds of the median over outputs of the distance from the hold's GP input to the nearest "
                     "training input, in each output's own length scales (GpCorrection::CalcCoverage)."});
  claims->push_back({p + "gp_coverage_rich", "(not in the paper)", rich.coverage, "length scales",
                     "The same for " + rich_how + "."});
}

// One evaluation seed of an arm: its runs, every configuration on them, and its claims.
SeedResult RunSeed(const Arm& arm, const MujocoTwin& twin, const ArmSetup& a, uint64_t seed,
                   const Context& ctx) {
  MujocoProtocolOptions o = a.o;
  o.eval_seed = seed;
  const fs::path dir = a.dir / ("seed_" + std::to_string(seed));
  EnsureWritableDir(dir.string());
  const std::vector<MujocoRunSummary> runs =
      WriteMujocoExperiments(twin, o, kEvaluationRuns, dir.string(), ctx.threads);
  double simulated = 0.0, cpu = 0.0;
  for (const MujocoRunSummary& s : runs) {
    simulated += s.duration;
    cpu += s.cpu_seconds;
  }
  RunEstimates(arm, a.dir, dir, ctx, a.configs);
  EvaluationOptions eo;
  eo.min_true_force = 0.5 * o.push_force_min;
  const Scores nominal = ScoreConfig(dir, "nominal", o, eo);
  const Scores learned = ScoreConfig(dir, "learned", o, eo);
  const Scores momentum = ScoreConfig(dir, "momentum", o, eo);
  SeedResult r;
  EvaluateCurve(arm, a, dir, twin.nominal(), o, ctx, &r);
  std::string flags;
  for (const std::string& f : arm.common_flags) flags += " " + f;
  const std::string gamma = "--gamma0=" + Fmt(arm.gamma0);
  AddEventClaims(arm.name, "",
                 "Learned observer (softdob_estimate --observer=learned --gp, the GP of Algorithm 1 on the paper's 9 "
                 "holds plus " + std::to_string(a.curve_holds.back()) + " random holds, the training README recommends; " +
                     gamma + flags + ", calibrated):",
                 learned, &r.claims);
  AddEventClaims(arm.name, ".nominal", "Nominal observer (softdob_estimate --observer=constant " + gamma + flags + ", calibrated):",
                 nominal, &r.claims);
  AddEventClaims(arm.name, ".momentum",
                 "Full-dynamics momentum observer on model (1) (softdob_estimate --observer=momentum " +
                     gamma + flags + ", qd from the filtered derivative of q at 50 rad/s, calibrated):",
                 momentum, &r.claims);
  AddGpClaims(arm.name, r, nominal, o, &r.claims);
  r.claims.push_back({"heldout." + arm.name + ".realtime_factor", "(not in the paper)",
                      cpu > 0 ? simulated / cpu : 0.0, "1",
                      "Arm seconds simulated per CPU second by the MuJoCo twin over the evaluation runs (" +
                          Fmt(simulated) + " s of arm time; each run on one thread, the mocap inverse map included; "
                          "CPU, not wall, time so that a shared machine's load does not move it)."});
  return r;
}

// The claims of several seeds as one: the mean of each claim's per-seed values (every seed
// gives the same ids in the same order), the values and their range in the note.
std::vector<Claim> MergeSeeds(const std::vector<SeedResult>& results, const std::vector<uint64_t>& seeds) {
  std::vector<Claim> merged = results.front().claims;
  std::string names;
  for (uint64_t s : seeds) names += (names.empty() ? "" : ", ") + std::to_string(s);
  for (size_t i = 0; i < merged.size(); ++i) {
    Claim& c = merged[i];
    for (const SeedResult& r : results) {
      CHECK_EQ(r.claims.at(i).id, c.id);
      c.per_seed.push_back(r.claims[i].value);
    }
    c.value = Mean(c.per_seed);
    std::string values;
    for (double v : c.per_seed) values += (values.empty() ? "" : ", ") + Fmt(v);
    c.note = "Mean over the evaluation seeds " + names + " (per seed: " + values + "); at seed " +
             std::to_string(seeds.front()) + ": " + c.note;
  }
  return merged;
}

// curve.csv (the mean over seeds of every point) and the training-curve figure.
void WriteCurve(const Arm& arm, const ArmSetup& a, const std::vector<SeedResult>& results, const Context& ctx) {
  const size_t n = a.curve_holds.size();
  Eigen::MatrixXd table = Eigen::MatrixXd::Zero(n, 7);
  for (const SeedResult& r : results) {
    for (size_t i = 0; i < n; ++i) {
      const CurvePoint& c = r.curve[i];
      Eigen::RowVectorXd row(7);
      row << c.random_holds, c.samples, c.error, c.ratio, c.worst, c.coverage, r.gates[i];
      table.row(i) += row / double(results.size());
    }
  }
  const fs::path rich = a.dir / "rich";
  WriteCsv((rich / "curve.csv").string(),
           {"random_holds", "samples", "error_N", "ratio", "worst_hold_ratio", "coverage", "gate"}, table);
  PlotTrainingCurve(arm.name, rich / "curve.csv", fs::path(ctx.out) / "figures");
}

std::vector<uint64_t> HeldoutSeeds(const Context& ctx) {
  if (!ctx.heldout_seeds.empty()) return ctx.heldout_seeds;
  const std::vector<uint64_t> seeds = EvaluationSeeds();
  return ctx.quick ? std::vector<uint64_t>{seeds.front()} : seeds;
}

std::vector<Claim> ArmClaims(const Arm& arm, const Context& ctx) {
  const std::string model_file = std::string(SOFTDOB_SOURCE_DIR) + "/data/models/" + arm.name + ".yaml";
  ArmSetup a;
  a.dir = fs::path(ctx.out) / "heldout" / arm.name;
  EnsureWritableDir(a.dir.string());
  const Model model = ReadModelFile(model_file);
  const MujocoTwin twin(model, ReadMujocoTruthOptions(model_file, model.num_segments()));
  a.o = ReadMujocoProtocolOptions(model_file);
  if (ctx.quick) a.o = a.o.Quick();
  // Seed-independent: training (the paper's 9 holds, and the richer protocol's log, whose
  // beginnings are the curve's logs), calibration, and every GP.
  WriteMujocoExperiments(twin, a.o, {"training", "calibration"}, a.dir.string(), ctx.threads);
  MujocoProtocolOptions rich = a.o;
  rich.training_random_holds = CurveHolds(ctx.quick).back();
  EnsureWritableDir((a.dir / "rich").string());
  WriteMujocoExperiments(twin, rich, {"training"}, (a.dir / "rich").string(), ctx.threads);
  RunLearnPsi(arm, a.dir, a.dir / "training_log.csv", a.dir / "psi", a.dir / "learn_psi.log");
  a.curve_holds = {0};
  for (int K : CurveHolds(ctx.quick)) a.curve_holds.push_back(K);
  a.curve_gps.resize(a.curve_holds.size());
  ParallelFor(static_cast<int>(a.curve_holds.size()), ctx.threads,
              [&](int i) { a.curve_gps[i] = TrainCurveGp(arm, a.dir, a.curve_holds[i], a.o); });
  // The learned configuration is the richer protocol's GP (what README tells a user to
  // train); the paper's 9 holds' GP runs on the holds only (the gp_error claims).
  a.configs = {{"nominal", {"--observer=constant"}},
               {"learned", LearnedFlags(arm, a.curve_gps.back())},
               {"learned_paper", LearnedFlags(arm, a.curve_gps.front()), false},
               {"momentum", {"--observer=momentum"}}};
  const std::vector<double> kappa = CalibrateContactModelErrors(arm, twin, a.dir, a.o, ctx, &a.configs);
  const std::vector<uint64_t> seeds = HeldoutSeeds(ctx);
  std::vector<SeedResult> results;
  for (uint64_t seed : seeds) results.push_back(RunSeed(arm, twin, a, seed, ctx));
  // README's held-out figure: the learned observer on the first seed's pushes.
  const fs::path figures = fs::path(ctx.out) / "figures";
  fs::create_directories(figures);
  fs::copy_file(a.dir / ("seed_" + std::to_string(seeds.front())) / "est_learned_pushes" / "estimate.png",
                figures / ("heldout_" + arm.name + "_pushes.png"), fs::copy_options::overwrite_existing);
  WriteCurve(arm, a, results, ctx);
  std::vector<Claim> claims = MergeSeeds(results, seeds);
  for (size_t i = 0; i < a.configs.size(); ++i) {
    if (!a.configs[i].all_runs) continue;
    const std::string infix = a.configs[i].name == "learned" ? "" : "." + a.configs[i].name;
    claims.push_back({"heldout." + arm.name + infix + ".contact_model_error", "(not in the paper)", kappa[i], "1",
                      "The contact inference's relative model error kappa for this observer, calibrated on the 505 "
                      "tuning seed's pushes at their true points (mean chi2 / (1 + kappa^2 d2 / nq) = dof; "
                      "DIR/heldout/" + arm.name + "/tuning_505), passed as --localise_model_error to every evaluation run."});
  }
  double in_with = 0.0, in_without = 0.0;
  const double in_sample =
      InSampleReduction(arm, a.dir, a.dir / ("seed_" + std::to_string(seeds.front())), a.o, &in_with, &in_without);
  claims.push_back({"heldout." + arm.name + ".gp_error_insample_reduction",
                    "18x (paper: 1.27 -> 0.07 N, in-sample)", in_sample, "1",
                    "In-sample, the paper's measure: the mean contact-free tip-force error over the second half "
                    "of the 9 training holds, nominal observer over the learned one (the GP of those 9 holds, gated), " +
                        Fmt(in_without) + " N / " + Fmt(in_with) + " N (no evaluation seed)."});
  return claims;
}

std::vector<Claim> HeldoutClaims(const Context& ctx) {
  std::vector<Claim> all;
  for (const Arm& arm : Arms()) {
    std::vector<Claim> c = ArmClaims(arm, ctx);
    all.insert(all.end(), c.begin(), c.end());
  }
  return all;
}

}  // namespace

SOFTDOB_REGISTER_CLAIMS(heldout, HeldoutClaims);

}  // namespace softdob::reproduce
