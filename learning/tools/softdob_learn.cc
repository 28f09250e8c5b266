// softdob_learn: fits a multi-output GP regression y = f(x) from a CSV table and writes
// DIR/gp.yaml (the model, gp_io.h) and DIR/summary.json (hyperparameters, log marginal
// likelihood, restarts, time, held-out error when --holdout > 0). Generic: any numeric
// columns as inputs and outputs. Exit code 0 on success, 2 on bad input (message on
// stderr naming file, line and column where it applies), 1 on any other failure.
#include <gflags/gflags.h>
#include <glog/logging.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "learning/errors.h"
#include "learning/gp_io.h"
#include "learning/multi_output_gp.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/internal/tool_main.h"

DEFINE_string(data, "", "CSV file with a header line naming every column (required).");
DEFINE_string(inputs, "", "Comma-separated input column names, e.g. q0,q1,q2 (required).");
DEFINE_string(outputs, "", "Comma-separated output column names, one GP each (required).");
DEFINE_string(out, "", "Output folder; receives gp.yaml and summary.json (required, created).");
DEFINE_string(kernel, "se", "Kernel: se (ARD squared exponential) or matern52 (ARD Matern 5/2).");
DEFINE_string(mean, "constant", "Mean function: zero, constant or linear (coefficients by GLS).");
DEFINE_int32(restarts, 3, "L-BFGS starts per output (>= 1): the data-driven default plus "
                          "restarts-1 seeded perturbations.");
DEFINE_uint64(seed, 1, "Seed of the restarts, the held-out split and the inducing inputs.");
DEFINE_double(holdout, 0.0, "Fraction in [0, 1) of rows held out (seeded) to report RMSE and "
                            "95% interval coverage in summary.json; 0 fits on all rows.");
DEFINE_int32(sparse, 0, "0: exact GP. M > 0: VFE sparse GP with M inducing inputs chosen from "
                        "the data (k-means++), prediction cost independent of N.");
DEFINE_int32(threads, 1, "Threads for the fit (outputs, or restarts of one output, in parallel); "
                         "results do not depend on it.");
DEFINE_int32(max_iterations, 200, "L-BFGS iterations per start.");
DEFINE_string(predict, "", "Optional CSV with the input columns: writes DIR/predictions.csv with "
                           "<output>_mean and <output>_var (latent variance) per output.");

namespace {

using softdob::InputError;
namespace learning = softdob::learning;


std::vector<std::string> SplitNames(const std::string& list, const std::string& flag) {
  std::vector<std::string> names;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name.empty()) throw InputError("", 0, "--" + flag, "empty column name in '" + list + "'");
    names.push_back(name);
  }
  if (names.empty()) throw InputError("", 0, "--" + flag, "expected at least one column name");
  return names;
}

Eigen::MatrixXd SelectColumns(const softdob::CsvTable& table, const std::vector<std::string>& names) {
  Eigen::MatrixXd M(table.rows(), names.size());
  for (size_t j = 0; j < names.size(); ++j) M.col(j) = table.Column(names[j]);
  return M;
}

Eigen::MatrixXd Rows(const Eigen::MatrixXd& M, const std::vector<int>& rows) {
  Eigen::MatrixXd out(rows.size(), M.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(i) = M.row(rows[i]);
  return out;
}

nlohmann::json ToJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

void ValidateFlags() {
  if (FLAGS_data.empty()) throw InputError("", 0, "--data", "required");
  if (FLAGS_inputs.empty()) throw InputError("", 0, "--inputs", "required");
  if (FLAGS_outputs.empty()) throw InputError("", 0, "--outputs", "required");
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "required");
  if (!learning::ParseKernelType(FLAGS_kernel)) throw InputError("", 0, "--kernel", "expected se or matern52, got " + FLAGS_kernel);
  if (!learning::ParseMeanType(FLAGS_mean)) throw InputError("", 0, "--mean", "expected zero, constant or linear, got " + FLAGS_mean);
  if (FLAGS_restarts < 1) throw InputError("", 0, "--restarts", "expected >= 1");
  if (!(FLAGS_holdout >= 0.0 && FLAGS_holdout < 1.0)) throw InputError("", 0, "--holdout", "expected a fraction in [0, 1)");
  if (FLAGS_sparse < 0) throw InputError("", 0, "--sparse", "expected >= 0");
  if (FLAGS_threads < 1) throw InputError("", 0, "--threads", "expected >= 1");
  if (FLAGS_max_iterations < 1) throw InputError("", 0, "--max_iterations", "expected >= 1");
}

// The seeded held-out split (Fisher-Yates with 53-bit uniforms: the same on every
// platform), each part in row order. Throws InputError when fewer than 2 training rows are
// left.
struct RowSplit {
  std::vector<int> train, test;
};
RowSplit SplitRows(int rows) {
  std::vector<int> order(rows);
  std::iota(order.begin(), order.end(), 0);
  const int n_holdout = static_cast<int>(std::lround(FLAGS_holdout * rows));
  if (n_holdout > 0) {
    std::mt19937_64 rng(FLAGS_seed ^ 0x5eedf00dULL);
    for (int i = rows - 1; i > 0; --i) {
      const int j = static_cast<int>(static_cast<double>(rng() >> 11) * 0x1.0p-53 * (i + 1));
      std::swap(order[i], order[std::min(j, i)]);
    }
  }
  RowSplit split;
  split.train.assign(order.begin() + n_holdout, order.end());
  split.test.assign(order.begin(), order.begin() + n_holdout);
  std::sort(split.train.begin(), split.train.end());
  std::sort(split.test.begin(), split.test.end());
  if (split.train.size() < 2) {
    throw InputError(FLAGS_data, 0, "--holdout", "leaves " + std::to_string(split.train.size()) +
                                                     " training rows, expected at least 2");
  }
  return split;
}

learning::GpOptions GpOptionsFromFlags() {
  learning::GpOptions options;
  options.kernel = *learning::ParseKernelType(FLAGS_kernel);
  options.mean = *learning::ParseMeanType(FLAGS_mean);
  options.num_inducing = FLAGS_sparse;
  options.inducing_seed = FLAGS_seed;
  options.fit.restarts = FLAGS_restarts;
  options.fit.seed = FLAGS_seed;
  options.fit.num_threads = FLAGS_threads;
  options.fit.max_iterations = FLAGS_max_iterations;
  options.fit.log_progress = true;
  return options;
}

// Fits on the training rows; data and numerical errors become InputError (a bad row named
// by its line in the CSV).
learning::MultiOutputFitSummary FitTrainingRows(learning::MultiOutputGp* gp,
                                                const softdob::CsvTable& table,
                                                const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                                                const std::vector<int>& train) {
  try {
    return gp->Fit(Rows(X, train), Rows(Y, train));
  } catch (const learning::DataError& e) {
    const int line = e.row() >= 0 ? table.lines[train[e.row()]] : 0;
    throw InputError(FLAGS_data, line, "", e.what());
  } catch (const learning::NumericalError& e) {
    throw InputError(FLAGS_data, 0, "", std::string("cannot fit: ") + e.what());
  }
}

// One output's hyperparameters, likelihood and restarts.
nlohmann::json OutputFitJson(const std::string& output, const learning::Hyperparameters& hyper,
                             double lml, const learning::FitSummary& s) {
  nlohmann::json o;
  o["output"] = output;
  o["signal_variance"] = hyper.signal_variance();
  o["length_scales"] = ToJson(hyper.length_scales());
  o["noise_variance"] = hyper.noise_variance();
  o["theta"] = ToJson(hyper.Pack());
  o["theta_order"] = "log signal variance, log length scales (inputs order), log noise variance";
  o[FLAGS_sparse > 0 ? "vfe_bound" : "log_marginal_likelihood"] = lml;
  o["best_restart"] = s.best;
  o["fit_seconds"] = s.seconds;
  o["restarts"] = nlohmann::json::array();
  for (const learning::RestartSummary& r : s.restarts) {
    nlohmann::json rj;
    rj["initial_theta"] = ToJson(r.initial_theta);
    rj["theta"] = ToJson(r.theta);
    rj["log_marginal_likelihood"] = r.usable ? nlohmann::json(r.log_marginal_likelihood) : nlohmann::json(nullptr);
    rj["usable"] = r.usable;
    rj["iterations"] = r.iterations;
    rj["evaluations"] = r.evaluations;
    rj["seconds"] = r.seconds;
    rj["message"] = r.message;
    o["restarts"].push_back(rj);
  }
  return o;
}

// summary.json but the held-out scores, the prediction time and the total time.
nlohmann::json FitSummaryJson(const learning::MultiOutputGp& gp,
                              const learning::MultiOutputFitSummary& fit,
                              const std::vector<std::string>& input_names,
                              const std::vector<std::string>& output_names,
                              const RowSplit& split) {
  nlohmann::json summary;
  summary["data"] = FLAGS_data;
  summary["inputs"] = input_names;
  summary["outputs"] = output_names;
  summary["kernel"] = FLAGS_kernel;
  summary["mean"] = FLAGS_mean;
  summary["model"] = FLAGS_sparse > 0 ? "sparse_vfe" : "exact";
  summary["num_inducing"] = FLAGS_sparse > 0 ? gp.sparse_output(0).num_inducing() : 0;
  summary["rows_train"] = split.train.size();
  summary["rows_holdout"] = split.test.size();
  summary["restarts"] = FLAGS_restarts;
  summary["seed"] = FLAGS_seed;
  summary["threads"] = FLAGS_threads;
  summary["fit_seconds"] = fit.seconds;
  summary["success"] = fit.success();
  summary["fits"] = nlohmann::json::array();
  const std::vector<learning::Hyperparameters> hyper = gp.hyperparameters();
  const Eigen::VectorXd lml = gp.log_marginal_likelihoods();
  for (size_t j = 0; j < output_names.size(); ++j) {
    summary["fits"].push_back(OutputFitJson(output_names[j], hyper[j], lml[j], fit.outputs[j]));
  }
  return summary;
}

// Held-out RMSE and coverage of the 95 % interval of a new observation (noise included).
nlohmann::json HoldoutJson(const learning::MultiOutputGp& gp, const Eigen::MatrixXd& X,
                           const Eigen::MatrixXd& Y, const std::vector<int>& test,
                           learning::PredictWorkspace* ws) {
  Eigen::VectorXd mean, var;
  const int r = static_cast<int>(Y.cols());
  Eigen::VectorXd se = Eigen::VectorXd::Zero(r), inside = Eigen::VectorXd::Zero(r);
  for (int i : test) {
    gp.Predict(X.row(i).transpose(), &mean, &var, ws, true);
    for (int j = 0; j < r; ++j) {
      const double e = Y(i, j) - mean[j];
      se[j] += e * e;
      inside[j] += std::abs(e) <= 1.959964 * std::sqrt(var[j]) ? 1.0 : 0.0;
    }
  }
  nlohmann::json h;
  h["rmse"] = ToJson((se / test.size()).array().sqrt().matrix());
  h["coverage95"] = ToJson(inside / test.size());
  LOG(INFO) << "held-out RMSE " << (se / test.size()).array().sqrt().transpose();
  return h;
}

// DIR/predictions.csv at the rows of --predict; its time into summary["predict_seconds"].
void WritePredictions(const learning::MultiOutputGp& gp,
                      const std::vector<std::string>& input_names,
                      const std::vector<std::string>& output_names,
                      learning::PredictWorkspace* ws, nlohmann::json* summary) {
  const softdob::CsvTable query = softdob::ReadCsv(FLAGS_predict, 1);
  const Eigen::MatrixXd Q = SelectColumns(query, input_names);
  std::vector<std::string> columns;
  for (const std::string& name : output_names) {
    columns.push_back(name + "_mean");
    columns.push_back(name + "_var");
  }
  Eigen::MatrixXd P(Q.rows(), 2 * output_names.size());
  Eigen::VectorXd mean, var;
  const auto tp = std::chrono::steady_clock::now();
  for (Eigen::Index i = 0; i < Q.rows(); ++i) {
    gp.Predict(Q.row(i).transpose(), &mean, &var, ws);
    for (size_t j = 0; j < output_names.size(); ++j) {
      P(i, 2 * j) = mean[j];
      P(i, 2 * j + 1) = var[j];
    }
  }
  (*summary)["predict_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count();
  softdob::WriteCsv(FLAGS_out + "/predictions.csv", columns, P);
}

int Run() {
  const auto t0 = std::chrono::steady_clock::now();
  ValidateFlags();
  const std::vector<std::string> input_names = SplitNames(FLAGS_inputs, "inputs");
  const std::vector<std::string> output_names = SplitNames(FLAGS_outputs, "outputs");
  softdob::EnsureWritableDir(FLAGS_out);
  const softdob::CsvTable table = softdob::ReadCsv(FLAGS_data, 2);
  const Eigen::MatrixXd X = SelectColumns(table, input_names);
  const Eigen::MatrixXd Y = SelectColumns(table, output_names);
  const RowSplit split = SplitRows(table.rows());

  const learning::GpOptions options = GpOptionsFromFlags();
  LOG(INFO) << "fitting " << output_names.size() << " output(s) on " << split.train.size()
            << " rows, " << input_names.size() << " inputs, kernel " << FLAGS_kernel << ", mean "
            << FLAGS_mean
            << (FLAGS_sparse > 0 ? ", sparse M = " + std::to_string(FLAGS_sparse) : ", exact");
  learning::MultiOutputGp gp(options);
  const learning::MultiOutputFitSummary fit = FitTrainingRows(&gp, table, X, Y, split.train);
  LOG(INFO) << fit.BriefReport();

  nlohmann::json summary = FitSummaryJson(gp, fit, input_names, output_names, split);
  learning::PredictWorkspace ws;
  if (!split.test.empty()) summary["holdout"] = HoldoutJson(gp, X, Y, split.test, &ws);
  if (!FLAGS_predict.empty()) WritePredictions(gp, input_names, output_names, &ws, &summary);
  learning::SaveGp(gp, FLAGS_out + "/gp.yaml");
  summary["total_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  softdob::WriteFileAtomic(FLAGS_out + "/summary.json", summary.dump(2) + "\n");
  LOG(INFO) << "wrote " << FLAGS_out << "/gp.yaml and summary.json";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Every L-BFGS step allocates and frees Eigen's GEMM packing buffers (several MB at
  // N >= 1000). With glibc's adaptive defaults the heap top is trimmed after each step and
  // regrown in the next, and every regrown page is a page fault: on the 2-core VM of issue
  // 4 that was a third of the fit at N = 1000 (3 starts: 2.7 s -> 1.7 s with these settings,
  // N = 2000: 13.1 s -> 11 s). Blocks below 32 MiB come from the heap and up to 256 MiB of
  // free heap top is kept for reuse (this process only; the library itself sets nothing).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
  return softdob::RunTool(
      argc, argv, "softdob_learn",
      "fit a Gaussian-process regression from a CSV table\n"
      "  softdob_learn --data=xy.csv --inputs=COLS --outputs=COLS --out=DIR [--kernel=se|matern52]\n"
      "      [--mean=zero|constant|linear] [--restarts=N] [--seed=S] [--holdout=FRACTION]\n"
      "      [--sparse=M] [--threads=T] [--predict=query.csv]\n"
      "One independent GP per output column (own hyperparameters), fitted by L-BFGS on the log\n"
      "marginal likelihood (VFE bound when --sparse > 0). Writes DIR/gp.yaml and DIR/summary.json.\n"
      "Exit code 0 on success, 2 on bad input.",
      [] {
        try {
          return Run();
        } catch (const learning::DataError& e) {
          throw InputError(FLAGS_data, 0, "", e.what());
        } catch (const InputError&) {
          throw;
        } catch (const std::exception& e) {  // NumericalError and anything unexpected
          std::cerr << "softdob_learn: error: " << e.what() << "\n";
          return 1;
        }
      });
}
