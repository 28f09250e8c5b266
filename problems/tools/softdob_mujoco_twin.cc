// softdob_mujoco_twin: an arm's MuJoCo twin (problems/mujoco_twin.h) run through the
// held-out evaluation protocol (problems/mujoco_protocol.h), writing what a lab would log.
//
//   softdob_mujoco_twin --model=data/models/soft_arm.yaml --out=out/soft_twin [--quick]
//       [--experiments=training,calibration,holds,motion,pushes,pole,table_no_contact,
//        table_contact,fast_motion] [--threads=2] [--links=N] [--training_random_holds=N]
//
// Writes, per run, OUT/NAME_log.csv (t [s], q0.. [m] from noisy mocap frames by the
// inverse map, u0.. [Pa or N m], then the truth a lab does not have: f_ext0..2 [N] and
// p_ext0..2 [m] in S_0, q_clean0.. [m]), OUT/NAME_frames.csv (the noisy segment-end frames
// e{k}_x.. [m], e{k}_qx..qw), OUT/NAME_motive.csv (the same frames as an OptiTrack Motive
// export, Y-up, mm, for softdob_frames with OUT/rigid_bodies.yaml),
// OUT/NAME_contacts.csv (the true contact episodes: kind,
// t_on, t_off [s], segment, s, mean force [N]); OUT/model.yaml (the nominal model the
// observers use, without the twin's truth), OUT/twin.xml (the MJCF) and OUT/summary.json
// (per run: samples, duration, wall and CPU seconds, real-time factor per CPU second,
// contacts, energy balance).
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/model_io.h"
#include "problems/mujoco_protocol.h"
#include "problems/mujoco_twin.h"
#include "problems/internal/tool_main.h"

DEFINE_string(model, "", "Arm model file with its twin: (and evaluation:) sections. Required.");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_string(experiments, "",
              "Comma-separated runs (default: all): training, calibration, holds, motion, "
              "pushes, pole, table_no_contact, table_contact, fast_motion.");
DEFINE_bool(quick, false, "The protocol's quick variant (fewer pushes, shorter logs).");
DEFINE_int32(threads, 2, "Runs simulated in parallel, >= 1.");
DEFINE_int32(links, 0, "Links per segment (0: the model file's twin: section).");
DEFINE_int32(training_random_holds, 0,
             "Random holds (training seed) appended to the paper's 9 training holds, >= 0: "
             "the richer training set.");
DEFINE_uint64(eval_seed, 404,
              "Seed of the evaluation runs (holds, motion, pushes, pole, tables): inputs, "
              "pushes, the table plan and the motion-capture noise. 404 (the default), 303 and "
              "505 are tuning sets; 1666, 8205 and 9163 are the held-out evaluation seeds of "
              "docs/evaluation.md: never design or tune anything on them.");

namespace softdob {
namespace {

int Run() {
  if (FLAGS_model.empty()) throw InputError("", 0, "--model", "a model file is required");
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  if (FLAGS_threads < 1) throw InputError("", 0, "--threads", "must be >= 1");
  if (FLAGS_links < 0) throw InputError("", 0, "--links", "must be >= 0");
  if (FLAGS_training_random_holds < 0) {
    throw InputError("", 0, "--training_random_holds", "must be >= 0");
  }
  const Model model = ReadModelFile(FLAGS_model);
  MujocoTruthOptions truth = ReadMujocoTruthOptions(FLAGS_model, model.num_segments());
  if (FLAGS_links > 0) truth.links_per_segment = FLAGS_links;
  MujocoProtocolOptions protocol = ReadMujocoProtocolOptions(FLAGS_model);
  if (FLAGS_quick) protocol = protocol.Quick();
  protocol.training_random_holds = FLAGS_training_random_holds;
  protocol.eval_seed = FLAGS_eval_seed;
  if (std::string e = protocol.Validate(); !e.empty()) throw InputError("", 0, "--eval_seed", e);
  std::vector<std::string> names = SplitCommaList(FLAGS_experiments);
  const std::vector<std::string> all = MujocoExperimentNames();
  if (names.empty()) names = all;
  for (const std::string& n : names) {
    if (std::find(all.begin(), all.end(), n) == all.end()) {
      throw InputError("", 0, "--experiments", "unknown run '" + n + "'");
    }
  }
  EnsureWritableDir(FLAGS_out);
  const MujocoTwin twin(model, truth);
  std::cerr << "softdob_mujoco_twin: " << model.name << ", " << twin.num_links() << " links, "
            << twin.nv() << " dofs; simulating " << names.size() << " runs on "
            << FLAGS_threads << " threads\n";
  const std::vector<MujocoRunSummary> runs =
      WriteMujocoExperiments(twin, protocol, names, FLAGS_out, FLAGS_threads);
  nlohmann::json j;
  j["model"] = FLAGS_model;
  j["links_per_segment"] = truth.links_per_segment;
  j["dofs"] = twin.nv();
  j["quick"] = FLAGS_quick;
  double simulated = 0.0, cpu = 0.0;
  for (const MujocoRunSummary& r : runs) {
    j["runs"].push_back({{"name", r.name},
                         {"samples", r.samples},
                         {"duration_s", r.duration},
                         {"wall_seconds", r.wall_seconds},
                         {"cpu_seconds", r.cpu_seconds},
                         {"realtime_factor", r.realtime_factor},
                         {"contacts", r.contacts},
                         {"energy_balance_error", r.energy_error}});
    simulated += r.duration;
    cpu += r.cpu_seconds;
    std::cerr << "  " << r.name << ": " << r.duration << " s simulated in " << r.cpu_seconds
              << " CPU s (" << r.realtime_factor << "x real time; wall " << r.wall_seconds
              << " s), " << r.contacts << " contacts\n";
  }
  j["realtime_factor"] = cpu > 0 ? simulated / cpu : 0.0;
  WriteFileAtomic((std::filesystem::path(FLAGS_out) / "summary.json").string(), j.dump(2) + "\n");
  std::cout << "softdob_mujoco_twin: " << simulated << " s of arm time, " << j["realtime_factor"]
            << "x real time (arm seconds per CPU second of a run's thread); wrote " << FLAGS_out
            << "\n";
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(argc, argv, "softdob_mujoco_twin",
                          "Run an arm's MuJoCo twin through the held-out evaluation protocol.\n"
                          "  softdob_mujoco_twin --model=ARM.yaml --out=DIR [--quick] "
                          "[--experiments=a,b] [--threads=N] [--links=N]",
                          softdob::Run);
}
