// Issue 16's heldout.* claims: both MuJoCo twins (data/models/paper_arm.yaml,
// soft_arm.yaml; problems/mujoco_twin.h) through the held-out evaluation protocol
// (problems/mujoco_protocol.h, docs/evaluation.md), scored only from what the CLI writes.
//
// Per arm: the twin writes its logs (training, calibration, and the evaluation runs on
// their own seed); softdob_learn_psi runs Algorithm 1 on the training log; softdob_estimate
// runs each evaluation log twice, with the nominal observer (eq. 11) and with the learned
// one (eq. 14, the GP), each calibrated on the calibration log (its covariance.json then
// reused); the events.csv and estimate.csv it writes are matched to the twin's true
// contacts by time overlap (estimation/evaluation.h). No truth timing reaches the
// estimator or the scoring of a localisation; no flag was chosen on these seeds.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
const std::vector<std::string> kFreeRuns = {"holds", "motion", "table_no_contact"};

// The learned observer's and the nominal observer's estimate runs of one arm.
struct Config {
  std::string name;  // "nominal", "learned"
  std::vector<std::string> flags;
};

// softdob_estimate on run `r` of an arm in configuration c, into DIR/est_C_R; the
// covariance either calibrated (--calibration_log) or read (--covariance).
void RunEstimate(const Arm& arm, const fs::path& dir, const Config& c, const std::string& r,
                 const std::string& covariance_flag, bool plot) {
  std::vector<std::string> args = {
      "--model=" + (dir / "model.yaml").string(), "--log=" + (dir / (r + "_log.csv")).string(),
      "--out=" + (dir / ("est_" + c.name + "_" + r)).string(),
      "--gamma0=" + std::to_string(arm.gamma0), "--point=3:1",
      plot ? "--plots=true" : "--plots=false", covariance_flag};
  args.insert(args.end(), c.flags.begin(), c.flags.end());
  args.insert(args.end(), arm.common_flags.begin(), arm.common_flags.end());
  RunJob(SOFTDOB_ESTIMATE_BIN, args, dir / ("est_" + c.name + "_" + r + ".log"));
}

void RunEstimates(const Arm& arm, const fs::path& dir, const Context& ctx,
                  const std::vector<Config>& configs) {
  // The calibration once per configuration (on the holds run), its covariance reused.
  for (const Config& c : configs) {
    RunEstimate(arm, dir, c, "holds", "--calibration_log=" + (dir / "calibration_log.csv").string(),
                false);
  }
  std::vector<std::pair<Config, std::string>> jobs;
  for (const Config& c : configs) {
    for (const auto& runs : {kContactRuns, kFreeRuns}) {
      for (const std::string& r : runs) {
        if (r != "holds") jobs.push_back({c, r});
      }
    }
  }
  ParallelFor(static_cast<int>(jobs.size()), ctx.threads, [&](int i) {
    const auto& [c, r] = jobs[i];
    // One plot per arm (the learned observer on the pushes: README's held-out figures).
    RunEstimate(arm, dir, c, r,
                "--covariance=" + (dir / ("est_" + c.name + "_holds") / "covariance.json").string(),
                c.name == "learned" && r == "pushes");
  });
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
  int free_events = 0;      // events on contact-free runs after the first settle
  double free_minutes = 0;  // their scored time
  SampleStats moving, resting, all_free;
};

Scores ScoreConfig(const fs::path& dir, const std::string& config, const MujocoProtocolOptions& o,
                   const EvaluationOptions& eo) {
  Scores s;
  for (const std::string& r : kContactRuns) {
    const CsvTable truth = ReadCsv((dir / (r + "_log.csv")).string());
    const fs::path est = dir / ("est_" + config + "_" + r);
    Eigen::MatrixXd f(truth.rows(), 3);
    for (int a = 0; a < 3; ++a) f.col(a) = truth.Column("f_ext" + std::to_string(a));
    const Evaluation e = EvaluateEvents(ReadContacts((dir / (r + "_contacts.csv")).string()),
                                        ReadEvents((est / "events.csv").string()),
                                        truth.Column("t"), f, eo);
    Accumulate(e, &s.contacts);
  }
  std::vector<bool> free_mask;
  for (const std::string& r : kFreeRuns) {
    const fs::path est = dir / ("est_" + config + "_" + r);
    for (const ScoredEvent& ev : ReadEvents((est / "events.csv").string())) {
      if (ev.t_start >= o.settle_time) ++s.free_events;
    }
    const CsvTable table = ReadCsv((est / "estimate.csv").string());
    const Eigen::VectorXd t = table.Column("t");
    s.free_minutes += (t[t.size() - 1] - o.settle_time) / 60.0;
    if (r == "motion") s.moving = EvaluateContactFree(table, MovingWindows(o));
    if (r == "holds") s.resting = EvaluateContactFree(table, RestingWindows(o));
  }
  return s;
}

// Issue 19's "never above 1.1 x without at any held-out posture": per contact-free hold of
// the evaluation run (its second half, as `resting`), the learned observer's mean tip-force
// error over the nominal one's; the largest ratio and its hold.
struct HoldRatio {
  double worst = 0.0;
  int hold = -1;
  int holds = 0;
};
HoldRatio WorstHoldRatio(const fs::path& learned_csv, const fs::path& nominal_csv,
                         const MujocoProtocolOptions& o) {
  const CsvTable learned = ReadCsv(learned_csv.string());
  const CsvTable nominal = ReadCsv(nominal_csv.string());
  HoldRatio r;
  const TimeWindows windows = RestingWindows(o);
  for (size_t k = 0; k < windows.size(); ++k) {
    const double with = EvaluateContactFree(learned, {windows[k]}).mean_force_error;
    const double without = EvaluateContactFree(nominal, {windows[k]}).mean_force_error;
    if (!(without > 0.0)) continue;
    ++r.holds;
    if (with / without > r.worst) {
      r.worst = with / without;
      r.hold = static_cast<int>(k);
    }
  }
  return r;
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

// Median over the evaluation holds (at 3/4 of each, the scored second half) of the median
// over outputs of GpCorrection::CalcCoverage: how far the evaluation postures are from what
// the GP of gp_file has seen, in its own length scales.
double EvaluationCoverage(const fs::path& gp_file, const Model& model, const CsvTable& holds,
                          const MujocoProtocolOptions& o) {
  learning::GpInputRecord record;
  auto gp = std::make_shared<learning::MultiOutputGp>(learning::LoadGp(gp_file.string(), -1, -1, &record));
  GpInputOptions inputs;
  ApplyGpInputRecord(record, gp_file.string(), model.nq(), model.nu(), false, false, &inputs);
  GpCorrection correction(gp, model.nq(), model.nu(), inputs);
  const Eigen::VectorXd t = holds.Column("t");
  const Eigen::MatrixXd Q = holds.Columns("q"), U = holds.Columns("u");
  std::vector<double> per_hold;
  Eigen::VectorXd r;
  for (int k = 0; k < o.eval_holds; ++k) {
    const Eigen::Index i = RowAt(t, o.settle_time + (k + 0.75) * o.eval_hold_time);
    correction.CalcCoverage(Q.row(i).transpose(), U.row(i).transpose(), &r);
    per_hold.push_back(Median(std::vector<double>(r.data(), r.data() + r.size())));
  }
  return Median(per_hold);
}

// Algorithm 1 on the first 9 + K holds, the learned observer on the evaluation holds.
CurvePoint RunCurvePoint(const Arm& arm, const fs::path& dir, const fs::path& rich, int K,
                         const Model& model, const MujocoProtocolOptions& o) {
  const fs::path k_dir = rich / ("holds_" + std::to_string(K));
  CutLog(rich / "training_log.csv", o.settle_time + (9 + K) * o.hold_time, k_dir / "training_log.csv");
  RunLearnPsi(arm, dir, k_dir / "training_log.csv", k_dir / "psi", k_dir / "learn_psi.log");
  std::vector<std::string> est = {"--model=" + (dir / "model.yaml").string(),
                                  "--log=" + (dir / "holds_log.csv").string(),
                                  "--out=" + (k_dir / "est").string(),
                                  "--gamma0=" + std::to_string(arm.gamma0), "--point=3:1",
                                  "--plots=false",
                                  "--calibration_log=" + (dir / "calibration_log.csv").string()};
  const std::vector<std::string> learned = LearnedFlags(arm, k_dir / "psi" / "gp.yaml");
  est.insert(est.end(), learned.begin(), learned.end());
  est.insert(est.end(), arm.common_flags.begin(), arm.common_flags.end());
  RunJob(SOFTDOB_ESTIMATE_BIN, est, k_dir / "estimate.log");
  CurvePoint c;
  c.random_holds = K;
  c.error = EvaluateContactFree(ReadCsv((k_dir / "est" / "estimate.csv").string()), RestingWindows(o))
                .mean_force_error;
  c.worst = WorstHoldRatio(k_dir / "est" / "estimate.csv", dir / "est_nominal_holds" / "estimate.csv", o).worst;
  const fs::path gp_file = k_dir / "psi" / "gp.yaml";
  c.samples = learning::LoadGp(gp_file.string()).num_samples();
  c.coverage = EvaluationCoverage(gp_file, model, ReadCsv((dir / "holds_log.csv").string()), o);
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
    << ": Algorithm 1 trained on the paper''s 9 holds plus K random holds, at 8 held-out holds'\n"
    << "set datafile separator ','\nset key autotitle columnhead\nset logscale x 2\n"
    << "set xrange [7:100]\nset xlabel 'training holds (9 + K)'\nset grid\n"
    << "set ylabel 'tip-force error, learned / nominal'\nset yrange [0:*]\nset key top right\n"
    << "plot " << f << " using ($1+9):4 with linespoints lw 2 pt 7 title 'mean over the held-out holds', "
    << f << " using ($1+9):5 with linespoints lw 2 pt 5 dt 2 title 'worst held-out hold', "
    << "1 with lines lc rgb 'black' dt 3 title 'nominal observer (1)', "
    << "0.5 with lines lc rgb '#c00000' dt 4 title 'issue 19 target (0.5)'\n"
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
double InSampleReduction(const Arm& arm, const fs::path& dir, const MujocoProtocolOptions& o,
                         double* with, double* without) {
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
                                     "--covariance=" + (dir / (learned ? "est_learned_holds" : "est_nominal_holds") /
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

// The curve: K = 0 (the paper's 9 holds: the main learned run) and every CurveHolds K;
// DIR/rich/curve.csv and DIR/../../figures/heldout_ARM_training_curve.png.
std::vector<CurvePoint> TrainingCurve(const Arm& arm, const MujocoTwin& twin, MujocoProtocolOptions o,
                                      const fs::path& dir, const Context& ctx, double nominal_error,
                                      double learned_error, double learned_worst) {
  const std::vector<int> holds = CurveHolds(ctx.quick);
  const fs::path rich = dir / "rich";
  EnsureWritableDir(rich.string());
  o.training_random_holds = holds.back();
  WriteMujocoExperiments(twin, o, {"training"}, rich.string(), ctx.threads);
  const Model& model = twin.nominal();
  std::vector<CurvePoint> curve(holds.size() + 1);
  curve[0] = {0, learning::LoadGp((dir / "psi" / "gp.yaml").string()).num_samples(), learned_error,
              learned_error / nominal_error, learned_worst,
              EvaluationCoverage(dir / "psi" / "gp.yaml", model, ReadCsv((dir / "holds_log.csv").string()), o)};
  ParallelFor(static_cast<int>(holds.size()), ctx.threads, [&](int i) {
    curve[i + 1] = RunCurvePoint(arm, dir, rich, holds[i], model, o);
    curve[i + 1].ratio = curve[i + 1].error / nominal_error;
  });
  Eigen::MatrixXd table(curve.size(), 6);
  for (size_t i = 0; i < curve.size(); ++i) {
    const CurvePoint& c = curve[i];
    table.row(i) << c.random_holds, c.samples, c.error, c.ratio, c.worst, c.coverage;
  }
  WriteCsv((rich / "curve.csv").string(),
           {"random_holds", "samples", "error_N", "ratio", "worst_hold_ratio", "coverage"}, table);
  PlotTrainingCurve(arm.name, rich / "curve.csv", fs::path(ctx.out) / "figures");
  return curve;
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
  out->push_back({p + "detection_rate", "(issue 16; the paper: 100 % of 12 pole pushes)",
                  e.detection_rate, "1", base + ": a contact is detected when an event of events.csv starts in it (estimation/evaluation.h)."});
  out->push_back({p + "masked_contacts", "(issue 16)", double(e.masked), "count",
                  base + ": contacts inside an event that began before them."});
  out->push_back({p + "delay_s", "(issue 16)", Median(e.delays), "s",
                  base + ": median t_detect - true onset over " + std::to_string(e.delays.size()) + " detected contacts."});
  out->push_back({p + "duration_error_s", "(issue 16)", Median(abs_dur), "s",
                  base + ": median |event end - true release|."});
  out->push_back({p + "false_events_per_min", "(issue 16)", minutes > 0 ? s.free_events / minutes : 0.0, "1/min",
                  how + " " + std::to_string(s.free_events) + " events on " + Fmt(minutes) +
                      " min of contact-free runs (random holds, random motion, the untouched table) after the first settle."});
  out->push_back({p + "false_alarm_rate", "(issue 16: the nominal --false_alarm_rate is 0.01)", fa, "1",
                  how + " fraction of contact-free samples with the statistic above the detector's ON threshold (random motion after the first settle, and the second half of every random hold)."});
  out->push_back({p + "nees_moving", "(issue 16: chi-square mean nq)", s.moving.nees, "1",
                  how + " mean tau_hat^T Sigma^-1 tau_hat over " + std::to_string(s.moving.samples) +
                      " samples of contact-free random motion; nq = " + std::to_string(s.moving.nq) + "."});
  out->push_back({p + "nees_resting", "(issue 16: chi-square mean nq)", s.resting.nees, "1",
                  how + " the same over the second half of " + std::to_string(s.resting.samples / 1) +
                      " samples of random holds; nq = " + std::to_string(s.resting.nq) + "."});
  out->push_back({p + "segment_accuracy", "(issue 16)", e.segment_accuracy, "1",
                  base + ": localised segment (events.csv, at the event's own peak) equal to the true one, over " +
                      std::to_string(e.localised) + " localised detections."});
  out->push_back({p + "arc_error", "(issue 16)", Median(e.arc_errors), "segment lengths",
                  base + ": median |arc position (segment - 1 + s) localised - true|."});
  out->push_back({p + "force_ratio_median", "(issue 16)", Median(e.force_ratios), "1",
                  base + ": median ||f at the localised point|| / ||true force at the event's peak|| (true force >= min_true_force), over " +
                      std::to_string(e.force_ratios.size()) + "."});
  out->push_back({p + "direction_cosine_median", "(issue 16)", Median(e.direction_cosines), "1",
                  base + ": median cosine between the localised force and the true one at the event's peak."});
}

std::vector<Claim> ArmClaims(const Arm& arm, const Context& ctx) {
  const std::string model_file = std::string(SOFTDOB_SOURCE_DIR) + "/data/models/" + arm.name + ".yaml";
  const fs::path dir = fs::path(ctx.out) / "heldout" / arm.name;
  EnsureWritableDir(dir.string());
  const Model model = ReadModelFile(model_file);
  const MujocoTwin twin(model, ReadMujocoTruthOptions(model_file, model.num_segments()));
  MujocoProtocolOptions o = ReadMujocoProtocolOptions(model_file);
  if (ctx.quick) o = o.Quick();
  const std::vector<MujocoRunSummary> runs =
      WriteMujocoExperiments(twin, o, MujocoExperimentNames(), dir.string(), ctx.threads);
  double simulated = 0.0, cpu = 0.0;
  for (const MujocoRunSummary& r : runs) {
    simulated += r.duration;
    cpu += r.cpu_seconds;
  }
  RunLearnPsi(arm, dir, dir / "training_log.csv", dir / "psi", dir / "learn_psi.log");
  const std::vector<std::string> gp_flags = LearnedFlags(arm, dir / "psi" / "gp.yaml");
  // The full-dynamics momentum observer (issue 18) with its default velocity filter (50 rad/s).
  const std::vector<Config> configs = {{"nominal", {"--observer=constant"}},
                                       {"learned", gp_flags},
                                       {"momentum", {"--observer=momentum"}}};
  RunEstimates(arm, dir, ctx, configs);
  EvaluationOptions eo;
  eo.min_true_force = 0.5 * o.push_force_min;
  const Scores nominal = ScoreConfig(dir, "nominal", o, eo);
  const Scores learned = ScoreConfig(dir, "learned", o, eo);
  const Scores momentum = ScoreConfig(dir, "momentum", o, eo);
  std::string flags;
  for (const std::string& f : arm.common_flags) flags += " " + f;
  const std::string gamma = "--gamma0=" + Fmt(arm.gamma0);
  std::vector<Claim> claims;
  AddEventClaims(arm.name, "", "Learned observer (softdob_estimate --observer=learned --gp, " + gamma + flags + ", calibrated):",
                 learned, &claims);
  AddEventClaims(arm.name, ".nominal", "Nominal observer (softdob_estimate --observer=constant " + gamma + flags + ", calibrated):",
                 nominal, &claims);
  AddEventClaims(arm.name, ".momentum",
                 "Full-dynamics momentum observer on model (1) (softdob_estimate --observer=momentum " +
                     gamma + flags + ", qd from the filtered derivative of q at 50 rad/s, calibrated):",
                 momentum, &claims);
  claims.push_back({"heldout." + arm.name + ".gp_error_without", "1.27 N (paper, in-sample)",
                    nominal.resting.mean_force_error, "N",
                    "Mean ||f_hat|| at the tip (--point=3:1) over the second half of " + std::to_string(o.eval_holds) +
                        " contact-free random holds (evaluation seed), nominal observer."});
  claims.push_back({"heldout." + arm.name + ".gp_error_with", "0.07 N (paper, in-sample)",
                    learned.resting.mean_force_error, "N",
                    "The same with the GP of Algorithm 1 trained on the paper's 9 holds (training seed)."});
  const HoldRatio worst = WorstHoldRatio(dir / "est_learned_holds" / "estimate.csv",
                                         dir / "est_nominal_holds" / "estimate.csv", o);
  claims.push_back({"heldout." + arm.name + ".gp_error_ratio", "(issue 19: <= 1.1 with the paper's 9 holds)",
                    learned.resting.mean_force_error / nominal.resting.mean_force_error, "1",
                    "heldout." + arm.name + ".gp_error_with / gp_error_without: the GP of the paper's 9 training holds, "
                    "confidence-gated (softdob_estimate's default, learned_observer.h), at the held-out holds."});
  claims.push_back({"heldout." + arm.name + ".gp_error_worst_hold_ratio", "(issue 19: <= 1.1 at every held-out posture)",
                    worst.worst, "1",
                    "The largest per-hold ratio of the mean tip-force error, learned over nominal, over the " +
                        std::to_string(worst.holds) + " held-out holds (second half of each), at hold " +
                        std::to_string(worst.hold) + "."});
  double in_with = 0.0, in_without = 0.0;
  const double in_sample = InSampleReduction(arm, dir, o, &in_with, &in_without);
  claims.push_back({"heldout." + arm.name + ".gp_error_insample_reduction",
                    "18x (paper: 1.27 -> 0.07 N, in-sample); issue 19: >= 10", in_sample, "1",
                    "In-sample, the paper's measure: the mean contact-free tip-force error over the second half "
                    "of the 9 training holds, nominal observer over the learned one (their GP, gated), " +
                        Fmt(in_without) + " N / " + Fmt(in_with) + " N."});
  const std::vector<CurvePoint> curve =
      TrainingCurve(arm, twin, o, dir, ctx, nominal.resting.mean_force_error,
                    learned.resting.mean_force_error, worst.worst);
  const CurvePoint& rich = curve.back();
  const std::string rich_how = "the GP of Algorithm 1 trained on the paper's 9 holds plus " +
                               std::to_string(rich.random_holds) + " random holds (training seed; " +
                               std::to_string(rich.samples) + " steady states)";
  claims.push_back({"heldout." + arm.name + ".gp_error_ratio_rich", "(issue 19: <= 0.5 after a richer training protocol)",
                    rich.ratio, "1",
                    "The mean contact-free tip-force error at the held-out holds with " + rich_how +
                        ", over the nominal observer's (" + Fmt(rich.error) + " N / " +
                        Fmt(nominal.resting.mean_force_error) + " N). The curve over K: DIR/heldout/" + arm.name +
                        "/rich/curve.csv, figures/heldout_" + arm.name + "_training_curve.png."});
  claims.push_back({"heldout." + arm.name + ".gp_error_worst_hold_ratio_rich", "(issue 19: never above 1.1)",
                    rich.worst, "1", "The largest per-hold ratio of the same, over the held-out holds."});
  claims.push_back({"heldout." + arm.name + ".gp_coverage", "(issue 19: the coverage report)", curve[0].coverage,
                    "length scales",
                    "How far the held-out holds are from the training data of the paper's 9 holds: the median over "
                    "holds of the median over outputs of the distance from the hold's GP input to the nearest "
                    "training input, in each output's own length scales (GpCorrection::CalcCoverage)."});
  claims.push_back({"heldout." + arm.name + ".gp_coverage_rich", "(issue 19: the coverage report)", rich.coverage,
                    "length scales", "The same for " + rich_how + "."});
  claims.push_back({"heldout." + arm.name + ".realtime_factor", "(issue 16: >= 10)",
                    cpu > 0 ? simulated / cpu : 0.0, "1",
                    "Arm seconds simulated per CPU second by the MuJoCo twin (" + Fmt(simulated) +
                        " s of arm time; each run on one thread, the mocap inverse map included; CPU, not wall, time so that a shared machine's load does not move it)."});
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
