// ident_se_calibration: are the identification's standard errors the spread of its
// estimates? Seeded repeats of an arm's identification log on its MuJoCo twin
// (problems/mujoco_twin.h; the protocol's training run, problems/mujoco_protocol.h), the
// same physics and inputs, only the motion-capture noise reseeded; softdob::Identify on
// each (the options below, as softdob_identify's defaults plus --rest_threshold); per
// parameter the spread of the estimates (sample standard deviation over the repeats) over
// the mean reported standard error, classic and sandwich (identification/identify.h 3, 3b).
//
//   ident_se_calibration --model=data/models/soft_arm.yaml --repeats=8 [--rest_threshold=2e-3]
//
// Prints one row per parameter and the medians over parameters of spread / SE. With R
// repeats a spread is uncertain by about 1 / sqrt(2 (R - 1)) (25 % at R = 8).
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include "identification/identify.h"
#include "problems/model_io.h"
#include "problems/mujoco_protocol.h"
#include "problems/mujoco_twin.h"

DEFINE_string(model, "", "Arm model file with twin: and evaluation: sections. Required.");
DEFINE_int32(repeats, 8, "Seeded repeats of the training log (mocap noise seeds 1..N), >= 2.");
DEFINE_double(rest_threshold, 2e-3, "Rest detector threshold [m] (softdob_identify's flag).");
DEFINE_bool(transients, true, "Also the damping stage.");
DEFINE_bool(full_dynamics, false, "Damping on the full model (1).");
DEFINE_bool(quick, false, "The protocol's quick variant of the training run.");

namespace softdob {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int Run() {
  const Model nominal = ReadModelFile(FLAGS_model);
  const MujocoTwin twin(nominal, ReadMujocoTruthOptions(FLAGS_model, nominal.num_segments()));
  MujocoProtocolOptions protocol = ReadMujocoProtocolOptions(FLAGS_model);
  if (FLAGS_quick) protocol = protocol.Quick();
  IdentificationOptions o;
  o.rest.q_threshold = FLAGS_rest_threshold;
  o.transients = FLAGS_transients;
  o.full_dynamics = FLAGS_full_dynamics;
  std::vector<IdentificationResult> fits;
  for (int r = 1; r <= FLAGS_repeats; ++r) {
    MujocoRun run = MakeMujocoExperiment(twin, protocol, "training");
    run.mocap_seed = r;
    const MujocoLog sim = twin.Simulate(run);
    CHECK(sim.ok) << sim.error;
    IdentLog log;
    log.name = "training seed " + std::to_string(r);
    log.t = sim.t;
    log.q = sim.q;
    log.u = sim.u;
    fits.push_back(Identify(nominal, {log}, o));
    std::cerr << "repeat " << r << ": " << fits.back().seconds << " s\n";
  }
  std::vector<double> classic_ratio, sandwich_ratio;
  std::printf("%-34s %12s %12s %12s %12s %9s %9s\n", "parameter", "mean", "spread",
              "classic se", "sandwich se", "sp/cl", "sp/sw");
  for (size_t i = 0; i < fits[0].parameters.size(); ++i) {
    std::vector<double> v, c, s;
    bool ok = true;
    for (const auto& f : fits) {
      const ParameterEstimate& p = f.parameters[i];
      ok = ok && p.identifiable && std::isfinite(p.std_error);
      v.push_back(p.value);
      c.push_back(p.std_error);
      s.push_back(p.std_error_sandwich);
    }
    double mean = 0, mc = 0, ms = 0, var = 0;
    for (size_t k = 0; k < v.size(); ++k) {
      mean += v[k] / v.size();
      mc += c[k] / v.size();
      ms += s[k] / v.size();
    }
    for (double x : v) var += (x - mean) * (x - mean) / (v.size() - 1);
    const double spread = std::sqrt(var);
    std::printf("%-34s %12.5g %12.4g %12.4g %12.4g %9.3g %9.3g%s\n",
                fits[0].parameters[i].name.c_str(), mean, spread, mc, ms, spread / mc,
                spread / ms, ok ? "" : "  (not identifiable in some repeat: left out)");
    if (!ok) continue;
    classic_ratio.push_back(spread / mc);
    if (std::isfinite(ms)) sandwich_ratio.push_back(spread / ms);
  }
  std::printf("median spread / classic se: %.3g over %zu parameters\n", Median(classic_ratio),
              classic_ratio.size());
  std::printf("median spread / sandwich se: %.3g over %zu parameters\n", Median(sandwich_ratio),
              sandwich_ratio.size());
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_minloglevel = google::GLOG_ERROR;
  CHECK(!FLAGS_model.empty()) << "--model is required";
  CHECK_GE(FLAGS_repeats, 2);
  return softdob::Run();
}
