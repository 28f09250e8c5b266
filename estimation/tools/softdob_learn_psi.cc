// softdob_learn_psi: the paper's Algorithm 1 over a training log. Runs the learned observer
// (eq. 14, sign corrected, constant gain gamma0) in the training phase, appends
// {q, tau_hat + Psi_hat(q)} to a multi-output GP at every detected steady state
// (||qhat'|| < eps with u constant for the dwell time; rank-one updates after the initial
// fit), refits the hyperparameters at the end and writes the GP of Psi_hat.
// (A separate binary from learning/tools/softdob_learn, the generic GP job.)
//
//   softdob_learn_psi --model=data/models/paper_arm.yaml --log=training.csv --out=DIR
//       [--gamma0=0.5 --eps=0 --dwell=2 --filter=0 --u_tol=0 --appends_per_hold=1 --gp_input=q]
//
// Writes DIR/gp.yaml (learning/gp_io.h; load with softdob_estimate --observer=learned
// --gp=DIR/gp.yaml), DIR/samples.csv (t, x.., y..) and DIR/summary.json. Exit 0 on
// success, 2 on bad input, 3 when the hyperparameter fit failed (some output had no usable
// start; the outputs are still written, fit_success false), 4 when fewer than 2 steady
// states were found (nothing written).

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "estimation/algorithm1.h"
#include "estimation/input_scales.h"
#include "learning/errors.h"
#include "learning/gp_io.h"
#include "problems/csv_table.h"
#include "problems/motion_log.h"
#include "problems/errors.h"
#include "problems/internal/tool_main.h"
#include "problems/model_io.h"

DEFINE_string(model, "", "Nominal model file (YAML, SI). Required.");
DEFINE_string(log, "", "Training log CSV: t [s], q0.. [m], u0.. (softdob twin log). Required.");
DEFINE_string(out, "", "Output folder. Required.");
DEFINE_double(gamma0, 0.5, "Observer gain [1/s] (the paper's arm: 0.5).");
DEFINE_double(eps, 0.0,
              "Steady-state threshold on ||qhat'|| [m/s] (Algorithm 1, line 5), >= 0. 0 "
              "(default): from the log, 3 x the median low-passed ||qhat'|| after the "
              "observer's first 5 / gamma0 s (a training log mostly holds still); "
              "summary.json's eps_m_per_s says what was used.");
DEFINE_double(dwell, 2.0, "Dwell time [s] the steady-state test must hold.");
DEFINE_double(filter, 0.0, "Low-pass time constant [s] of qhat' before the test (0: none).");
DEFINE_double(u_tol, 0.0,
              "Largest |u - u_hold| of a constant input, in u's unit (N m for torques, Pa for "
              "pressures), >= 0. 0 (default): from the log, 1e-3 of the largest range of a u "
              "coordinate (or 8 sd of u's sample noise when larger); summary.json's u_tolerance "
              "says what was used.");
DEFINE_int32(appends_per_hold, 1, "Samples appended per constant-input hold (>= 1).");
DEFINE_string(gp_input, "q", "GP input: q, qu ([q; gp_u_scale u]) or u (gp_u_scale u).");
DEFINE_double(gp_u_scale, 0,
              "Scale of u in the GP input for --gp_input=qu or u; 0 (default): 1 / the largest "
              "range of a u coordinate over the log, so that Pa and N m inputs both come out O(1). "
              "Recorded in gp.yaml, which softdob_estimate then uses.");
DEFINE_bool(noise_priors, false,
            "Floor the GP's length scales on q at 3x the mocap noise and its noise variances at "
            "what that noise alone puts into tau_hat (algorithm1.h), the noise estimated from the "
            "log (EstimateWhiteNoiseSd). Off by default: with a few single-sample targets whose "
            "noise is as large as their spread the floored fit explains them as noise and the "
            "gate then switches Psi_hat off (README). false: the box of learning/gp_fit.h only.");
DEFINE_string(kernel, "se", "GP kernel: se or matern52.");
DEFINE_int32(restarts, 3, "Hyperparameter fit starts (>= 1).");
DEFINE_int32(num_inducing, 0,
             "0: exact GP. M > 0: sparse (VFE) GP with up to M inducing inputs, for long training "
             "runs: an append costs O(nq M^2) and a prediction O(nq M^2) whatever the samples.");
DEFINE_uint64(seed, 1, "Seed of the fit restarts.");
DEFINE_double(max_gap, 1.0,
              "Largest accepted interval between log samples [s] (a longer hole, e.g. dropped "
              "motion-capture frames, is an error); 0: no limit.");

namespace softdob {
namespace {

// summary.json's per-hold diagnostic (one entry per constant-input hold), and on stdout a
// line for each hold at least as long as the dwell that gave no sample, saying why (at most
// 20), and one line counting the shorter ones (ramps sample a new input every row: each is
// a "hold" of one sample, and a short step cannot give a sample by construction).
nlohmann::json HoldsJson(const std::vector<HoldDiagnostic>& holds, double dwell) {
  constexpr int kMaxLines = 20;
  nlohmann::json a = nlohmann::json::array();
  int i = 0, printed = 0, short_holds = 0;
  for (const HoldDiagnostic& h : holds) {
    a.push_back({{"t_start_s", h.t_start}, {"t_end_s", h.t_end}, {"appended", h.appended},
                 {"qhat_dot_end_m_per_s", h.qhat_dot_end}, {"qhat_dot_min_m_per_s", h.qhat_dot_min},
                 {"longest_quiet_s", h.longest_quiet}, {"steady", h.appended > 0}, {"reason", h.reason}});
    if (h.appended == 0 && h.t_end - h.t_start < dwell) {
      ++short_holds;
    } else if (h.appended == 0 && ++printed <= kMaxLines) {
      std::cout << "softdob_learn_psi: hold " << i << " [" << h.t_start << ", " << h.t_end
                << "] s gave no sample: " << h.reason << "\n";
    }
    ++i;
  }
  if (printed > kMaxLines) {
    std::cout << "softdob_learn_psi: ... and " << printed - kMaxLines
              << " more holds without a sample (summary.json: holds)\n";
  }
  if (short_holds > 0) {
    std::cout << "softdob_learn_psi: " << short_holds << " constant-input stretches shorter than the dwell ("
              << dwell << " s: ramps, short steps) gave no sample (summary.json: holds)\n";
  }
  return a;
}

// --eps=0: SteadyStateThresholdFromData (algorithm1.h), printed, with a warning when the log
// is not mostly holds; *record gets its numbers for summary.json.
double EpsFromData(const Model& model, const Algorithm1Options& o, const Eigen::VectorXd& t,
                   const Eigen::MatrixXd& q, const Eigen::MatrixXd& u, nlohmann::json* record) {
  const SteadyStateThreshold s = SteadyStateThresholdFromData(model, FLAGS_gamma0, o, t, q, u);
  std::cout << "softdob_learn_psi: eps = " << s.eps << " m/s from the log (3 x the median ||qhat'|| "
            << s.rest << " m/s; its 99th percentile " << s.motion << " m/s)\n";
  LOG_IF(WARNING, !s.separated)
      << FLAGS_log << ": eps from the data (" << s.eps << " m/s) is not below half of the log's "
      << "fast motion (99th percentile of ||qhat'|| " << s.motion
      << " m/s): the log does not hold still most of the time, so its median is motion, not rest; "
         "give --eps";
  *record = {{"median_m_per_s", s.rest}, {"p99_m_per_s", s.motion}, {"rows", s.rows},
             {"separated", s.separated}};
  return s.eps;
}

int Run() {
  const auto start = std::chrono::steady_clock::now();
  if (FLAGS_model.empty()) throw InputError("", 0, "--model", "a model file is required");
  if (FLAGS_log.empty()) throw InputError("", 0, "--log", "a log file is required");
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  if (!(FLAGS_gamma0 > 0)) throw InputError("", 0, "--gamma0", "must be positive");
  Algorithm1Options o;
  if (!(FLAGS_eps >= 0.0)) throw InputError("", 0, "--eps", "must be >= 0 (0: from the data)");
  o.qhat_dot_threshold = FLAGS_eps > 0 ? FLAGS_eps : 1.0;  // 0: set from the log below
  o.dwell_time = FLAGS_dwell;
  o.qhat_dot_filter_time = FLAGS_filter;
  if (!(FLAGS_u_tol >= 0.0)) throw InputError("", 0, "--u_tol", "must be >= 0 (0: from the data)");
  o.max_appends_per_hold = FLAGS_appends_per_hold;
  o.inputs.input = ParseGpInput(FLAGS_gp_input);
  o.inputs.u_scale = FLAGS_gp_u_scale > 0 ? FLAGS_gp_u_scale : 1.0;  // auto: set from the log below
  if (FLAGS_gp_u_scale < 0) throw InputError("", 0, "--gp_u_scale", "must be >= 0 (0: from the data)");
  if (FLAGS_kernel == "se") {
    o.gp.kernel = learning::KernelType::kSquaredExponential;
  } else if (FLAGS_kernel == "matern52") {
    o.gp.kernel = learning::KernelType::kMatern52;
  } else {
    throw InputError("", 0, "--kernel", "expected se or matern52, got '" + FLAGS_kernel + "'");
  }
  o.gp.fit.restarts = FLAGS_restarts;
  o.gp.num_inducing = FLAGS_num_inducing;
  o.gp.fit.seed = FLAGS_seed;
  if (std::string e; !o.IsValid(&e)) throw InputError("", 0, "options", e);
  EnsureWritableDir(FLAGS_out);
  const std::filesystem::path out(FLAGS_out);

  const Model model = ReadModelFile(FLAGS_model);
  if (const std::string e = ValidateModel(model); !e.empty()) throw InputError(FLAGS_model, 0, "", e);
  const int nq = model.nq(), nu = model.nu();
  MotionLogOptions log_options;
  log_options.min_rows = 2;
  log_options.max_gap = FLAGS_max_gap;
  log_options.model_name = model.name;
  const MotionLog log = ReadMotionLog(FLAGS_log, nq, nu, log_options);
  const Eigen::VectorXd& t = log.t;
  const Eigen::MatrixXd& q = log.q;
  const Eigen::MatrixXd& u = log.u;

  // --gp_u_scale=0: 1 / the largest range of a u coordinate; --u_tol=0: 1e-3 of it
  // (input_scales.h), so that Pa and N m inputs both get defaults that fit.
  const InputScale u_range = CalcInputScale(u);
  if (FLAGS_gp_u_scale == 0) o.inputs.u_scale = GpUScaleFromData(u_range);
  o.u_tolerance = ResolveHoldTolerance(FLAGS_u_tol, u_range, "--u_tol");
  if (const std::string w = HoldToleranceWarning(o.u_tolerance, u_range, FLAGS_log + ": --u_tol"); !w.empty()) {
    LOG(WARNING) << w;
  }
  if (FLAGS_noise_priors && q.rows() >= 3) o.q_noise_sd = EstimateWhiteNoiseSd(q);
  nlohmann::json eps_json = nullptr;
  if (FLAGS_eps == 0) o.qhat_dot_threshold = EpsFromData(model, o, t, q, u, &eps_json);
  Algorithm1Trainer trainer(model, FLAGS_gamma0, o);
  const TrainingResult r = RunAlgorithm1(&trainer, t, q, u);
  const nlohmann::json holds = HoldsJson(r.holds, FLAGS_dwell);  // prints the holds without a sample
  const int n = static_cast<int>(r.samples.size());
  if (n < 2) {
    std::cerr << "softdob_learn_psi: " << n
              << " steady states found (need >= 2); loosen --eps or --dwell, or hold the "
                 "inputs longer\n";
    return 4;
  }
  learning::MultiOutputFitSummary fit;
  const bool fitted = trainer.Refit(&fit);
  learning::SaveGp(*trainer.gp(), (out / "gp.yaml").string(), MakeGpInputRecord(o.inputs, nq, nu));

  std::vector<std::string> cols = {"t"};
  const int p = static_cast<int>(r.samples[0].x.size());
  for (int i = 0; i < p; ++i) cols.push_back("x" + std::to_string(i));
  for (int i = 0; i < nq; ++i) cols.push_back("y" + std::to_string(i));
  Eigen::MatrixXd S(n, 1 + p + nq);
  for (int k = 0; k < n; ++k) {
    S(k, 0) = r.samples[k].t;
    S.row(k).segment(1, p) = r.samples[k].x.transpose();
    S.row(k).tail(nq) = r.samples[k].y.transpose();
  }
  WriteCsv((out / "samples.csv").string(), cols, S);

  nlohmann::json j;
  j["model"] = FLAGS_model;
  j["log"] = FLAGS_log;
  j["gamma0_per_s"] = FLAGS_gamma0;
  j["eps_m_per_s"] = o.qhat_dot_threshold;
  j["eps_from_data"] = eps_json;  // null with --eps given
  j["dwell_s"] = FLAGS_dwell;
  j["qhat_dot_filter_s"] = FLAGS_filter;
  j["u_tolerance"] = o.u_tolerance;
  j["u_tolerance_from_data"] = FLAGS_u_tol == 0;
  j["gp_input"] = FLAGS_gp_input;
  j["gp_u_scale"] = o.inputs.u_scale;
  j["gp_u_scale_from_data"] = FLAGS_gp_u_scale == 0;
  j["q_noise_sd_m"] = o.q_noise_sd;  // [] with --noise_priors=false
  j["samples"] = n;
  std::vector<double> times;
  for (const auto& s : r.samples) times.push_back(s.t);
  j["sample_times_s"] = times;
  j["rejected_rows"] = r.rejected;
  j["fit"] = fit.BriefReport();
  j["fit_success"] = fit.success();
  j["holds"] = holds;
  j["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");
  std::cout << "softdob_learn_psi: " << n << " steady-state samples; wrote "
            << (out / "gp.yaml").string() << ", samples.csv, summary.json\n";
  if (!fitted) {
    std::cerr << "softdob_learn_psi: the GP hyperparameter fit failed (" << fit.BriefReport()
              << "); " << (out / "gp.yaml").string()
              << " keeps the failed outputs' initial hyperparameters\n";
    return 3;
  }
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_learn_psi",
      "Algorithm 1 of Della Santina et al. 2020 over a training log: learns Psi_hat(q) (GP)\n"
      "from the learned observer's steady states.\n"
      "  softdob_learn_psi --model=M.yaml --log=training.csv --out=DIR [--gamma0=0.5]\n"
      "      [--eps=0 --dwell=2 --filter=0 --u_tol=0 --appends_per_hold=1 --gp_input=q|qu|u]\n"
      "Writes DIR/gp.yaml, DIR/samples.csv, DIR/summary.json. Exit: 0 ok, 2 bad input,\n"
      "3 the hyperparameter fit failed (files written, fit_success false), 4 fewer than 2\n"
      "steady states (nothing written).",
      [] {
        try {
          return softdob::Run();
        } catch (const softdob::learning::DataError& e) {
          throw softdob::InputError(FLAGS_log, 0, "", e.what());
        }
      });
}
