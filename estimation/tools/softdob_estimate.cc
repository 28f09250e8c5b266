// softdob_estimate: runs a nominal disturbance observer (paper eq. 11 or 12, the general
// class of eq. 3) over a logged run and maps the estimate to Cartesian forces.
//
//   softdob_estimate --model=data/models/paper_simulation.yaml --log=out/sim1/log.csv \
//       --observer=variable --out=out/est1 [--gamma0=10 --p=10 --weight=10] [--point=2:0.5]
//
// Writes OUT/estimate.csv, OUT/summary.json and, with gnuplot, OUT/estimate.png in the
// layout of the paper's Fig. 4 (q over time; tau_hat solid against tau_ext dashed when the
// log has ground truth; f_hat against f_ext with --point). Exit 0 on success, 2 on bad
// input (message on stderr).

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "estimation/cartesian_force.h"
#include "estimation/disturbance_observer.h"
#include "estimation/estimate_metrics.h"
#include "estimation/gains_io.h"
#include "estimation/learned_observer.h"
#include "learning/errors.h"
#include "learning/gp_io.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/tool_main.h"
#include "problems/gnuplot.h"
#include "problems/model_io.h"

DEFINE_string(model, "", "Model file (YAML, SI units; see problems/model_io.h). Required.");
DEFINE_string(log, "",
              "Log CSV with columns t [s], q0.. [m] (nq of the model), u0.. (nu of the model: "
              "N m for paired torques, Pa for chambers); optional ground truth tau_ext0.. [N], "
              "f_ext0..2 [N], p_ext0..2 [m] (softdob_simulate's log.csv). t strictly "
              "increasing; any sample interval. Required.");
DEFINE_string(observer, "constant",
              "constant: eq. (11), gamma = gamma0; variable: eq. (12), third-order filter of q "
              "with pole p and gamma = gamma0 / (2 (1 + ||weight * eta3||^2)); learned: eq. (14) "
              "(sign corrected, tau_hat = gamma0 D (q - qhat)) with Psi_hat from --gp, "
              "constant gain gamma0 (the paper's arm: 0.5).");
DEFINE_string(gp, "", "--observer=learned: GP model file of Psi_hat (softdob_learn_psi's gp.yaml).");
DEFINE_string(gp_input, "q", "--observer=learned: GP input, q, qu ([q; gp_u_scale u]) or u (gp_u_scale u).");
DEFINE_double(gp_u_scale, 1e-5, "--observer=learned with --gp_input=qu: scale of u in the GP input.");
DEFINE_string(gains, "",
              "Gains file (YAML, estimation/gains_io.h; softdob_tune writes it): the gain-schedule "
              "observer of eq. (3) with those gains. Overrides --observer, --gamma0, --p, --weight.");
DEFINE_double(gamma0, 10.0, "gamma0 [1/s], > 0 (paper: 10).");
DEFINE_double(p, 10.0, "Pole p of the eq. (12) filter [1/s], > 0 (paper: 10).");
DEFINE_double(weight, 10.0, "Desensitisation weight w of eq. (12) [s^2/m], >= 0 (paper: 10).");
DEFINE_string(hold, "foh",
              "Inputs between samples: foh (linear, default) or zoh (held at the new sample).");
DEFINE_string(point, "",
              "Contact point SEG:S for the Cartesian map f = pinv(Jc^T) tau_hat: segment SEG in "
              "1..n (base to tip), fraction S in [0, 1] along it. Default: each segment tip.");
DEFINE_string(pinv, "truncated", "Pseudo-inverse of Jc^T: truncated or damped.");
DEFINE_double(pinv_tol, 1e-2, "truncated: relative singular-value cut-off, in (0, 1).");
DEFINE_double(pinv_damping, 1e-3, "damped: lambda (dimensionless, like Jc [m/m]), >= 0.");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_bool(plots, true, "Write PNG plots when gnuplot is installed.");
DEFINE_int32(progress_rows, 20000,
             "Print a progress line every this many rows on stderr (logs longer than it).");

namespace softdob {
namespace {

struct PointSpec {
  bool given = false;
  int segment = 0;  // 0-based
  double s = 1.0;
};

PointSpec ParsePoint(const std::string& text, int num_segments) {
  PointSpec p;
  if (text.empty()) return p;
  const size_t colon = text.find(':');
  auto bad = [&](const std::string& why) {
    return InputError("", 0, "--point", "expected SEG:S with SEG in 1.." +
                                            std::to_string(num_segments) +
                                            " and S in [0, 1], got '" + text + "': " + why);
  };
  if (colon == std::string::npos) throw bad("no ':'");
  try {
    size_t used = 0;
    const std::string seg = text.substr(0, colon), s = text.substr(colon + 1);
    const int segment = std::stoi(seg, &used);
    if (used != seg.size()) throw bad("SEG is not an integer");
    const double frac = std::stod(s, &used);
    if (used != s.size()) throw bad("S is not a number");
    if (segment < 1 || segment > num_segments) throw bad("SEG out of range");
    if (!(frac >= 0.0 && frac <= 1.0)) throw bad("S out of range");
    p.given = true;
    p.segment = segment - 1;
    p.s = frac;
  } catch (const std::invalid_argument&) {
    throw bad("not a number");
  } catch (const std::out_of_range&) {
    throw bad("out of range");
  }
  return p;
}

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

std::string PlotScript(const std::filesystem::path& out, const std::string& log_path, int nq,
                       int nu, bool truth, bool point, bool f_truth, int f_col,
                       int f_truth_col) {
  const std::string est = (out / "estimate.csv").string();
  const int panels = point ? 3 : 2;
  std::ostringstream s;
  s << GnuplotHeader((out / "estimate.png").string(), 1000, 330 * panels);
  s << "set multiplot layout " << panels << ",1\nset xlabel 't [s]'\nset key outside right\n"
    << "set lmargin 10\nset rmargin 22\nset termoption noenhanced\n";
  // (a) q over time (Fig. 4a, d)
  s << "set title 'configuration q'\nset ylabel 'q [m]'\nplot ";
  for (int a = 0; a < nq; ++a) {
    s << (a ? ", " : "") << "'" << log_path << "' using 1:" << 2 + a << " with lines lw 2 lc "
      << a + 1 << " title 'q" << a << "'";
  }
  // (b) tau_hat solid, tau_ext dashed (Fig. 4b, c, e, f)
  s << "\nset title 'estimated tau_hat (solid) vs true tau_ext (dashed)'\nset ylabel 'tau [N]'\nplot ";
  for (int a = 0; a < nq; ++a) {
    s << (a ? ", " : "") << "'" << est << "' using 1:" << 2 + a << " with lines lw 2 lc " << a + 1
      << " title 'tau_hat" << a << "'";
  }
  if (truth) {
    for (int a = 0; a < nq; ++a) {
      s << ", '" << log_path << "' using 1:" << 2 + nq + nu + a << " with lines lw 2 dt 2 lc "
        << a + 1 << " notitle";
    }
  }
  s << "\n";
  if (point) {
    s << "set title 'Cartesian force at the contact point (solid), true (dashed)'\n"
         "set ylabel 'f [N]'\nplot ";
    const char* axes = "xyz";
    for (int c = 0; c < 3; ++c) {
      s << (c ? ", " : "") << "'" << est << "' using 1:" << f_col + c << " with lines lw 2 lc "
        << c + 1 << " title 'f_" << axes[c] << "'";
    }
    if (f_truth) {
      for (int c = 0; c < 3; ++c) {
        s << ", '" << log_path << "' using 1:" << f_truth_col + c << " with lines lw 2 dt 2 lc "
          << c + 1 << " notitle";
      }
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

int Run() {
  const auto start = std::chrono::steady_clock::now();
  if (FLAGS_model.empty()) throw InputError("", 0, "--model", "a model file is required");
  if (FLAGS_log.empty()) throw InputError("", 0, "--log", "a log file is required");
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  if (FLAGS_observer != "constant" && FLAGS_observer != "variable" &&
      FLAGS_observer != "learned") {
    throw InputError("", 0, "--observer",
                     "expected constant, variable or learned, got '" + FLAGS_observer + "'");
  }
  if (FLAGS_observer == "learned" && FLAGS_gp.empty()) {
    throw InputError("", 0, "--gp", "--observer=learned needs a GP file (--gp=FILE)");
  }
  GpInputOptions gp_inputs;
  gp_inputs.input = ParseGpInput(FLAGS_gp_input);
  gp_inputs.u_scale = FLAGS_gp_u_scale;
  ObserverOptions options;
  if (FLAGS_hold == "foh") {
    options.hold = SampleHold::kFirstOrder;
  } else if (FLAGS_hold == "zoh") {
    options.hold = SampleHold::kZeroOrder;
  } else {
    throw InputError("", 0, "--hold", "expected foh or zoh, got '" + FLAGS_hold + "'");
  }
  CartesianMapOptions map_options;
  if (FLAGS_pinv == "truncated") {
    map_options.method = CartesianMapOptions::Method::kTruncated;
  } else if (FLAGS_pinv == "damped") {
    map_options.method = CartesianMapOptions::Method::kDamped;
  } else {
    throw InputError("", 0, "--pinv", "expected truncated or damped, got '" + FLAGS_pinv + "'");
  }
  map_options.rel_tol = FLAGS_pinv_tol;
  map_options.damping = FLAGS_pinv_damping;
  if (std::string e; !map_options.IsValid(&e)) throw InputError("", 0, "--pinv_*", e);
  VariableGainParams vparams{FLAGS_gamma0, FLAGS_p, FLAGS_weight};
  if (!(FLAGS_gamma0 > 0) || !std::isfinite(FLAGS_gamma0)) {
    throw InputError("", 0, "--gamma0", "must be positive, got " + std::to_string(FLAGS_gamma0));
  }
  if (std::string e; FLAGS_observer == "variable" && !vparams.IsValid(&e)) {
    throw InputError("", 0, "--p/--weight", e);
  }
  // Fail before any work when the output cannot be written.
  EnsureWritableDir(FLAGS_out);
  const std::filesystem::path out(FLAGS_out);

  const Model model = ReadModelFile(FLAGS_model);
  if (const std::string e = ValidateModel(model); !e.empty()) {
    throw InputError(FLAGS_model, 0, "", e);
  }
  const int nq = model.nq(), nu = model.nu();
  const PointSpec point = ParsePoint(FLAGS_point, model.num_segments());

  const CsvTable table = ReadCsv(FLAGS_log, 1);
  CheckStrictlyIncreasing(table, "t");
  const Eigen::VectorXd t = table.Column("t");
  const int rows = table.rows();
  auto check_count = [&](const std::string& prefix, int expected, bool required) {
    const int got = table.CountColumns(prefix);
    if ((required || got > 0) && got != expected) {
      throw InputError(FLAGS_log, 1, prefix + "0..",
                       "expected " + std::to_string(expected) + " columns (model " +
                           model.name + "), got " + std::to_string(got));
    }
    return got > 0;
  };
  check_count("q", nq, true);
  if (nu > 0) check_count("u", nu, true);
  const bool truth = check_count("tau_ext", nq, false);
  const bool f_truth = check_count("f_ext", 3, false);
  const Eigen::MatrixXd q = table.Columns("q");
  const Eigen::MatrixXd u = nu > 0 ? table.Columns("u") : Eigen::MatrixXd::Zero(rows, 0);

  std::unique_ptr<DisturbanceObserver> obs;
  if (!FLAGS_gains.empty()) {
    obs = MakeScheduleObserver(model, ReadGainsFile(FLAGS_gains), options);
  } else if (FLAGS_observer == "learned") {
    std::shared_ptr<learning::MultiOutputGp> gp;
    try {
      gp = std::make_shared<learning::MultiOutputGp>(
          learning::LoadGp(FLAGS_gp, gp_inputs.InputDim(nq, nu), nq));
    } catch (const learning::DataError& e) {
      throw InputError(FLAGS_gp, 0, "--gp", e.what());
    }
    obs = MakeLearnedConstantGainObserver(
        model, FLAGS_gamma0, std::make_shared<GpCorrection>(gp, nq, nu, gp_inputs), options);
  } else if (FLAGS_observer == "constant") {
    obs = MakeConstantGainObserver(model, FLAGS_gamma0, options);
  } else {
    obs = MakeVariableGainObserver(model, vparams, options);
  }
  CartesianForceMapper mapper(model, map_options);
  const int nseg = model.num_segments();
  const int f_blocks = point.given ? 1 : nseg;
  // Columns: t, tau_hat (nq), per block f_hat (3) + residual + rank, qhat (nq), gamma,
  // correction, status.
  std::vector<std::string> cols = {"t"};
  for (int a = 0; a < nq; ++a) cols.push_back("tau_hat" + std::to_string(a));
  const int f_col = static_cast<int>(cols.size()) + 1;  // 1-based for gnuplot
  for (int b = 0; b < f_blocks; ++b) {
    const std::string pre = point.given ? "f_hat" : "tip" + std::to_string(b + 1) + "_f_hat";
    for (int c = 0; c < 3; ++c) cols.push_back(pre + std::to_string(c));
    cols.push_back(point.given ? "f_residual" : "tip" + std::to_string(b + 1) + "_f_residual");
    cols.push_back(point.given ? "f_rank" : "tip" + std::to_string(b + 1) + "_f_rank");
  }
  for (int a = 0; a < nq; ++a) cols.push_back("qhat" + std::to_string(a));
  cols.push_back("gamma");
  cols.push_back("correction");
  cols.push_back("status");
  Eigen::MatrixXd table_out(rows, static_cast<int>(cols.size()));

  Eigen::VectorXd qk(nq), uk(nu);
  std::vector<CartesianForce> tips;
  int64_t rejected = 0;
  Eigen::MatrixXd tau_hat(rows, nq);
  for (int k = 0; k < rows; ++k) {
    qk = q.row(k).transpose();
    uk = u.row(k).transpose();
    const UpdateStatus st = (k == 0 || !obs->is_reset()) ? obs->Reset(t[k], qk, uk)
                                                         : obs->Update(t[k], qk, uk);
    if (st != UpdateStatus::kOk) {
      ++rejected;
      LOG(WARNING) << FLAGS_log << ":" << table.lines[k] << ": sample rejected ("
                   << UpdateStatusName(st) << "); the estimate is held";
    }
    const Estimate& e = obs->estimate();
    tau_hat.row(k) = e.tau_hat.transpose();
    int c = 0;
    table_out(k, c++) = t[k];
    for (int a = 0; a < nq; ++a) table_out(k, c++) = e.tau_hat[a];
    if (point.given) {
      tips.resize(1);
      tips[0] = mapper.Map(qk, e.tau_hat, point.segment, point.s);
    } else {
      mapper.MapTips(qk, e.tau_hat, &tips);
    }
    for (const CartesianForce& f : tips) {
      for (int i = 0; i < 3; ++i) table_out(k, c++) = f.force[i];
      table_out(k, c++) = f.residual_norm;
      table_out(k, c++) = f.rank;
    }
    for (int a = 0; a < nq; ++a) table_out(k, c++) = e.qhat[a];
    table_out(k, c++) = e.gamma;
    table_out(k, c++) = e.correction;
    table_out(k, c++) = static_cast<int>(st);
    if (rows > FLAGS_progress_rows && FLAGS_progress_rows > 0 && (k + 1) % FLAGS_progress_rows == 0) {
      std::cerr << "softdob_estimate: " << k + 1 << " / " << rows << " rows\n";
    }
  }
  WriteCsv((out / "estimate.csv").string(), cols, table_out);

  nlohmann::json j;
  j["model"] = FLAGS_model;
  j["log"] = FLAGS_log;
  j["observer"] = FLAGS_gains.empty() ? FLAGS_observer : "gains";
  if (!FLAGS_gains.empty()) j["gains_file"] = FLAGS_gains;
  j["observer_description"] = obs->gain()->Describe();
  j["gamma0_per_s"] = FLAGS_gamma0;
  if (FLAGS_observer == "learned") {
    j["gp"] = FLAGS_gp;
    j["gp_input"] = FLAGS_gp_input;
  }
  if (FLAGS_observer == "variable") {
    j["pole_per_s"] = FLAGS_p;
    j["weight_s2_per_m"] = FLAGS_weight;
  }
  j["hold"] = FLAGS_hold;
  j["rows"] = rows;
  j["rejected_samples"] = rejected;
  j["gain_fallback_steps"] = obs->fallback_steps();
  j["t_final_s"] = t[rows - 1];
  j["tau_hat_final_N"] = ToVector(tau_hat.row(rows - 1).transpose());
  if (point.given) {
    j["point"] = {{"segment", point.segment + 1}, {"s", point.s}};
    j["f_hat_final_N"] = ToVector(tips[0].force);
    j["f_residual_final_N"] = tips[0].residual_norm;
    j["f_rank_final"] = tips[0].rank;
  }
  j["has_ground_truth"] = truth;
  if (truth) {
    const Eigen::MatrixXd tau_ext = table.Columns("tau_ext");
    const EstimateErrors e = CalcEstimateErrors(t, tau_hat, tau_ext);
    j["contact_time_s"] = e.has_contact ? nlohmann::json(e.contact_time) : nlohmann::json();
    j["steady_state_error_N"] = e.steady_state_error;
    j["steady_state_error_relative"] = e.steady_state_error_relative;
    j["peak_error_before_contact_N"] = e.peak_error_before_contact;
    j["rmse_N"] = e.rmse;
    j["rmse_per_component_N"] = ToVector(e.rmse_per_component);
    if (point.given && f_truth) {
      const Eigen::Vector3d f_ext = table.Columns("f_ext").row(rows - 1).transpose();
      j["f_error_final_N"] = (tips[0].force - f_ext).norm();
    }
  }
  j["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");

  bool plotted = false;
  if (FLAGS_plots && GnuplotAvailable()) {
    const int f_truth_col = 2 + nq + nu + (truth ? nq : 0);
    const std::string abs_log = std::filesystem::absolute(FLAGS_log).string();
    plotted = RunGnuplot((out / "estimate.png").string(),
                         PlotScript(out, abs_log, nq, nu, truth, point.given, f_truth, f_col,
                                    f_truth_col));
  }
  std::cout << "softdob_estimate: " << rows << " rows, " << rejected << " rejected; wrote "
            << (out / "estimate.csv").string() << ", summary.json"
            << (plotted ? ", estimate.png" : " (no plot)") << "\n";
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_estimate",
      "Estimate external forces on a PCC soft robot from a log of q and u with the nominal\n"
      "disturbance observers of Della Santina et al. 2020 (eq. 11: constant gain; eq. 12:\n"
      "variable gain), and map them to Cartesian forces at a body point.\n"
      "  softdob_estimate --model=M.yaml --log=log.csv --observer=constant|variable|learned\n"
      "      [--gamma0=10 --p=10 --weight=10] [--gp=gp.yaml --gp_input=q|qu|u]\n"
      "      [--point=SEG:S] --out=DIR\n"
      "Writes DIR/estimate.csv (t [s], tau_hat [N], f_hat [N], residual [N], rank, qhat [m],\n"
      "gamma [1/s], correction, status), DIR/summary.json (steady-state error, peak error\n"
      "before contact, RMSE [N] when the log has tau_ext) and DIR/estimate.png (gnuplot).\n"
      "Exit status: 0 success, 2 bad input.",
      softdob::Run);
}
