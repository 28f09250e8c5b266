// ident_se_calibration: are the identification's standard errors the spread of its
// estimates? Seeded repeats of an arm's identification log on its MuJoCo twin
// (se_calibration.h: what is reseeded, the options as softdob_identify's defaults plus
// --rest_threshold); per parameter the spread of the estimates (sample standard deviation
// over the repeats) over the mean reported standard error, classic and sandwich
// (identification/identify.h 3, 3b).
//
//   ident_se_calibration --model=data/models/soft_arm.yaml --repeats=8 [--rest_threshold=2e-3]
//       [--run=training --random_holds=9 --reseed_inputs] [--seed_offset=0]
//
// Prints one row per parameter, the medians over parameters of spread / SE and, per kind
// (stiffness, damping) and SE, the median and the worst factor max(ratio, 1 / ratio) (the
// ident.se_calibration.soft_arm.* claims). With R repeats a spread is uncertain by about
// 1 / sqrt(2 (R - 1)) (25 % at R = 8). The default seeds are a tuning range; the claims
// score offset 200 (se_calibration::kEvaluationOffset), which is not for choosing anything.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <atomic>
#include <iostream>
#include <thread>
#include <vector>

#include "benchmarks/identification/se_calibration.h"

DEFINE_string(model, "", "Arm model file with twin: and evaluation: sections. Required.");
DEFINE_int32(repeats, 8, "Seeded repeats of the log (mocap noise seeds 1..N), >= 2.");
DEFINE_double(rest_threshold, 2e-3, "Rest detector threshold [m] (softdob_identify's flag).");
DEFINE_bool(transients, true, "Also the damping stage.");
DEFINE_bool(full_dynamics, false, "Damping on the full model (1).");
DEFINE_bool(quick, false, "The protocol's quick variant.");
DEFINE_string(run, "training",
              "training (the 9 fixed holds, then --random_holds) or holds (only --random_holds "
              "random holds of hold_time, the protocol's holds run).");
DEFINE_int32(random_holds, 0, "Random holds (the protocol's training_random_holds, or the holds run's count).");
DEFINE_bool(reseed_inputs, false,
            "Repeat r also draws the random holds from seed 1000 + r: a new log of the "
            "protocol, not only new noise.");
DEFINE_int32(threads, 1, "Repeats run in parallel on this many threads.");
DEFINE_int32(seed_offset, 0,
             "Repeat r draws from seeds seed_offset + r (noise) and 1000 + seed_offset + r "
             "(inputs): 0 and 100 are tuning ranges, 200 softdob_reproduce's evaluation range.");

namespace softdob {
namespace {

int Run() {
  se_calibration::Options o;
  o.model_file = FLAGS_model;
  o.repeats = FLAGS_repeats;
  o.run = FLAGS_run;
  o.random_holds = FLAGS_random_holds;
  o.reseed_inputs = FLAGS_reseed_inputs;
  o.rest_threshold = FLAGS_rest_threshold;
  o.transients = FLAGS_transients;
  o.full_dynamics = FLAGS_full_dynamics;
  o.quick_protocol = FLAGS_quick;
  o.seed_offset = FLAGS_seed_offset;
  o.parallel_for = [](int n, const std::function<void(int)>& fn) {
    std::vector<std::thread> pool;
    std::atomic<int> next{0};
    for (int t = 0; t < std::max(1, FLAGS_threads); ++t) {
      pool.emplace_back([&] {
        for (int k = next++; k < n; k = next++) fn(k);
      });
    }
    for (auto& th : pool) th.join();
  };
  const se_calibration::Result r = se_calibration::Run(o);
  for (size_t k = 0; k < r.fit_seconds.size(); ++k) {
    std::cerr << "repeat " << k + 1 << ": " << r.fit_seconds[k] << " s\n";
  }
  std::printf("%-34s %12s %12s %12s %12s %9s %9s %9s\n", "parameter", "mean", "spread",
              "classic se", "sandwich se", "sw sd/sw", "sp/cl", "sp/sw");
  for (const auto& row : r.rows) {
    std::printf("%-34s %12.5g %12.4g %12.4g %12.4g %9.3g %9.3g %9.3g%s\n", row.name.c_str(),
                row.mean, row.spread, row.classic, row.sandwich, row.sandwich_sd / row.sandwich,
                row.spread / row.classic, row.spread / row.sandwich,
                row.identifiable ? "" : "  (not identifiable in some repeat: left out)");
  }
  std::printf("median spread / classic se: %.3g over %d parameters\n", r.median_classic,
              r.classic_count);
  std::printf("median spread / sandwich se: %.3g over %d parameters\n", r.median_sandwich,
              r.sandwich_count);
  for (const char* kind : {"stiffness.", "damping."}) {
    for (bool sandwich : {true, false}) {
      const se_calibration::KindSummary k = se_calibration::SummariseKind(r, kind, sandwich);
      std::printf("%s* spread / %s se: median %.3g, worst factor %.3g (%s, ratio %.3g) over %d\n",
                  kind, sandwich ? "sandwich" : "classic", k.median, k.worst,
                  k.worst_name.c_str(), k.worst_ratio, k.count);
    }
  }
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
