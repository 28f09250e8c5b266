// softdob_simulate: runs a scenario of the full PCC dynamics (1) and writes its log.
//
//   softdob_simulate --scenario=sim1 --out=out/sim1
//   softdob_simulate --list_scenarios
//
// Writes OUT/log.csv (t [s], q [m], u, tau_ext [N], f_ext [N], p_ext [m], q_true [m],
// qd_true [m/s]), OUT/model.yaml (the model simulated), OUT/summary.json and, with gnuplot,
// OUT/q.png (configuration over time, the layout of the paper's Fig. 4a).

#include <gflags/gflags.h>

#include "problems/internal/tool_main.h"
#include <glog/logging.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "problems/csv_table.h"
#include "problems/internal/gnuplot.h"
#include "problems/model_io.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"

DEFINE_string(scenario, "sim1", "Scenario name (see --list_scenarios).");
DEFINE_string(out, "", "Output folder (created; must be writable).");
DEFINE_bool(list_scenarios, false, "Print the known scenarios and exit.");
DEFINE_string(integrator, "cvode",
              "cvode (SUNDIALS BDF, stiff), dopri5 (adaptive Dormand-Prince 5(4)) or rk4 (fixed step).");
DEFINE_double(rk4_step, 2.5e-4, "RK4 step [s] (the problem is stiff: <= 5e-4 s at d = 0.1 m).");
DEFINE_double(rel_tol, 1e-8, "DOPRI5 relative tolerance.");
DEFINE_double(duration, 0, "Override the scenario duration [s] (0: the scenario's).");
DEFINE_double(sample_rate, 100, "Output sample rate [Hz] (motion capture: 100 Hz).");
DEFINE_double(noise_std, 0, "Std of white noise added to the logged q [m].");
DEFINE_uint64(seed, 1, "Seed of the measurement noise.");

namespace softdob {
namespace {

int Run() {
  if (FLAGS_list_scenarios) {
    for (const auto& s : ListScenarios()) std::cout << s.name << "\t" << s.description << "\n";
    return 0;
  }
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  Scenario sc = MakeScenario(FLAGS_scenario);
  if (!ParseIntegrator(FLAGS_integrator, &sc.options.integrator)) {
    throw InputError("", 0, "--integrator",
                     "expected cvode, dopri5 or rk4, got '" + FLAGS_integrator + "'");
  }
  sc.options.rk4_step = FLAGS_rk4_step;
  sc.options.rel_tol = FLAGS_rel_tol;
  if (FLAGS_duration > 0) sc.options.duration = FLAGS_duration;
  if (!(FLAGS_sample_rate > 0)) throw InputError("", 0, "--sample_rate", "must be positive");
  sc.options.sample_period = 1.0 / FLAGS_sample_rate;
  sc.options.q_noise_std = FLAGS_noise_std;
  sc.options.seed = FLAGS_seed;
  if (const std::string e = sc.options.Validate(); !e.empty()) throw InputError("", 0, "", e);
  EnsureWritableDir(FLAGS_out);
  LOG(INFO) << "simulating " << sc.name << " (" << sc.options.duration << " s, "
            << FLAGS_integrator << ")";
  const SimulationLog log = Simulate(sc);
  LOG(INFO) << "done: " << log.steps << " steps, " << log.rejected_steps << " rejected, "
            << log.wall_seconds << " s";
  const std::filesystem::path out(FLAGS_out);
  const int nq = sc.model.nq(), nu = sc.model.nu();
  WriteCsv((out / "log.csv").string(), LogColumns(nq, nu), LogTable(log));
  WriteModelFile((out / "model.yaml").string(), sc.model);
  nlohmann::json j;
  j["scenario"] = sc.name;
  j["description"] = sc.description;
  j["ok"] = log.ok;
  if (!log.ok) j["error"] = log.error;
  j["samples"] = log.t.size();
  j["duration_s"] = log.t.size() ? log.t[log.t.size() - 1] : 0.0;
  j["integrator"] = FLAGS_integrator;
  j["steps"] = log.steps;
  j["rejected_steps"] = log.rejected_steps;
  j["wall_seconds"] = log.wall_seconds;
  if (log.t.size() > 0) {
    const Eigen::Index last = log.t.size() - 1;
    j["q_final"] = [&] {
      std::vector<double> v(nq);
      for (int a = 0; a < nq; ++a) v[a] = log.q_true(last, a);
      return v;
    }();
    // Energy balance: E(t) - E(0) = W_ext - W_dissipated (to integrator tolerance).
    j["energy_balance_error_J"] =
        (log.energy[last] - log.energy[0]) - (log.ext_work[last] - log.dissipated[last]);
  }
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");
  std::string plot = GnuplotHeader((out / "q.png").string());
  plot += "set title '" + sc.name + ": configuration q'\nset xlabel 't [s]'\nset ylabel 'q [m]'\n";
  plot += "plot ";
  for (int a = 0; a < nq; ++a) {
    plot += std::string(a ? ", " : "") + "'" + (out / "log.csv").string() + "' using 1:" +
            std::to_string(2 + a) + " with lines lw 2";
  }
  plot += "\n";
  const bool plotted = RunGnuplot((out / "q.png").string(), plot);
  std::cout << "wrote " << (out / "log.csv").string() << ", model.yaml, summary.json"
            << (plotted ? ", q.png" : " (no gnuplot: no plot)") << "\n";
  return log.ok ? 0 : 1;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_simulate",
      "Simulate a PCC soft-robot scenario with the full dynamics (paper eq. 1).\n"
      "  softdob_simulate --scenario=sim1 --out=DIR\n  softdob_simulate --list_scenarios",
      softdob::Run);
}
