// softdob_twin: the digital twin of the paper's arm (problems/twin.h) run through the
// paper's experimental protocol (estimation/twin_scenarios.h), writing what a lab would
// log: one CSV per run (t, q from motion capture, u, plus the ground truth f_ext, p_ext,
// q_clean that a real lab does not have), the same run as a lab records it (the tracker's
// OptiTrack Motive export, which softdob_frames turns into q, and the controller's log of
// u), the nominal model file the observers use, and
// for the pole runs the true push events. These logs are the inputs of the demo pipeline
// (softdob_identify, softdob_learn_psi, softdob_estimate) exactly as a user's own logs
// would be.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "estimation/twin_scenarios.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/mocap_import.h"
#include "problems/model_io.h"
#include "problems/internal/tool_main.h"
#include "problems/twin.h"

DEFINE_string(experiments, "training,held_out,calibration,table,pole",
              "Comma-separated runs to simulate: training (9 contact-free holds: rest, each "
              "chamber, each neighbouring pair at 100 kPa), held_out (contact-free holds at "
              "random pressures), calibration (longer contact-free random holds, for "
              "softdob_estimate --calibration_log), table (chamber 2 at 50 and 75 kPa against a table edge), "
              "pole (--pole_sets sets of 12 pushes of a moving pole, 4 per segment).");
DEFINE_int32(pole_sets, 1, "Pole experiment sets (seeds 0..N-1: chamber pair and push order), >= 1.");
DEFINE_double(hold_time, 12.0, "Duration of each training / held-out hold [s], > 0.");
DEFINE_int32(held_out_holds, 8, "Number of held-out holds, >= 1.");
DEFINE_uint64(held_out_seed, 7, "Seed of the held-out pressures.");
DEFINE_double(calibration_hold_time, 24.0,
              "Duration of each calibration hold [s], > 0 (the covariance calibration skips "
              "5 / gamma = 10 s of each hold on the paper's arm).");
DEFINE_int32(calibration_holds, 8, "Number of calibration holds, >= 1.");
DEFINE_uint64(calibration_seed, 1007, "Seed of the calibration pressures (not the held-out ones).");
DEFINE_uint64(twin_seed, 1, "Seed of the twin's chamber-gain errors (the 'manufacturing' spread).");
DEFINE_uint64(mocap_seed, 1, "Seed of the motion-capture noise (each run adds its index).");
DEFINE_bool(nominal_truth, false,
            "Make the truth equal to the nominal model (no reality gap, no mocap noise): for "
            "checking the pipeline itself.");
DEFINE_int32(threads, 2, "Runs simulated in parallel, >= 1.");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");

namespace softdob {
namespace {

nlohmann::json VecJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void ValidateFlags() {
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  if (FLAGS_pole_sets < 1) throw InputError("", 0, "--pole_sets", "must be >= 1");
  if (!(FLAGS_hold_time > 0)) throw InputError("", 0, "--hold_time", "must be positive [s]");
  if (FLAGS_held_out_holds < 1) throw InputError("", 0, "--held_out_holds", "must be >= 1");
  if (FLAGS_threads < 1) throw InputError("", 0, "--threads", "must be >= 1");
  if (!(FLAGS_calibration_hold_time > 0)) {
    throw InputError("", 0, "--calibration_hold_time", "must be positive [s]");
  }
  if (FLAGS_calibration_holds < 1) throw InputError("", 0, "--calibration_holds", "must be >= 1");
  if (FLAGS_calibration_seed == FLAGS_held_out_seed) {
    throw InputError("", 0, "--calibration_seed", "must differ from --held_out_seed");
  }
}

// --experiments, each checked.
std::vector<std::string> Experiments() {
  const std::vector<std::string> experiments = SplitCommaList(FLAGS_experiments);
  if (experiments.empty()) throw InputError("", 0, "--experiments", "no experiment given");
  for (const std::string& e : experiments) {
    if (e != "training" && e != "held_out" && e != "calibration" && e != "table" && e != "pole") {
      throw InputError("", 0, "--experiments",
                       "unknown experiment '" + e +
                           "' (expected training, held_out, calibration, table, pole)");
    }
  }
  return experiments;
}

// The runs of the experiments in their order (mocap seeds counted from --mocap_seed), and
// the pole experiments among them.
struct Plan {
  std::vector<TwinRun> runs;
  std::vector<PoleExperiment> poles;
};
Plan PlanRuns(const Twin& twin, const TwinProtocolOptions& po,
              const std::vector<std::string>& experiments) {
  Plan plan;
  uint64_t mocap = FLAGS_mocap_seed;
  for (const std::string& e : experiments) {
    if (e == "training") plan.runs.push_back(MakeHoldRun("training", TrainingProgram(po), po, mocap++));
    if (e == "held_out") plan.runs.push_back(MakeHoldRun("held_out", HeldOutProgram(po), po, mocap++));
    if (e == "calibration") {
      TwinProtocolOptions pc = po;
      pc.hold_time = FLAGS_calibration_hold_time;
      pc.held_out_holds = FLAGS_calibration_holds;
      pc.held_out_seed = FLAGS_calibration_seed;
      plan.runs.push_back(MakeHoldRun("calibration", HeldOutProgram(pc), pc, mocap++));
    }
    if (e == "table") {
      const TableExperiment table = MakeTableExperiment(twin, po);
      plan.runs.push_back(table.no_contact);
      plan.runs.push_back(table.contact);
    }
    if (e == "pole") {
      for (int s = 0; s < FLAGS_pole_sets; ++s) {
        plan.poles.push_back(MakePoleExperiment(twin, po, static_cast<uint64_t>(s)));
        plan.runs.push_back(plan.poles.back().run);
      }
    }
  }
  return plan;
}

// Simulates the runs on --threads threads, a progress line as each finishes; the logs and
// each run's wall time [s].
std::vector<TwinLog> SimulateRuns(const Twin& twin, const std::vector<TwinRun>& runs,
                                  std::vector<double>* seconds) {
  std::vector<TwinLog> logs(runs.size());
  seconds->assign(runs.size(), 0.0);
  std::atomic<int> next{0};
  std::mutex print;
  int done = 0;
  auto worker = [&] {
    for (int i = next.fetch_add(1); i < static_cast<int>(runs.size()); i = next.fetch_add(1)) {
      const auto t0 = std::chrono::steady_clock::now();
      logs[i] = SimulateTwin(twin, runs[i]);
      (*seconds)[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::lock_guard<std::mutex> lock(print);
      ++done;
      std::cerr << "softdob_twin: [" << done << "/" << runs.size() << "] " << runs[i].name << " ("
                << runs[i].options.duration << " s simulated) in " << (*seconds)[i] << " s"
                << (logs[i].ok ? "" : " FAILED: " + logs[i].error) << "\n";
    }
  };
  std::cerr << "softdob_twin: simulating " << runs.size() << " run(s) on "
            << std::min<int>(FLAGS_threads, runs.size()) << " thread(s)\n";
  std::vector<std::thread> pool;
  for (int k = 0; k < std::min<int>(FLAGS_threads, runs.size()); ++k) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  return logs;
}

nlohmann::json TwinJson(const TwinOptions& to) {
  return {{"subsegments", to.subsegments},
          {"stiffness_variation", to.stiffness_variation},
          {"stiffening", to.stiffening},
          {"gain_spread", to.gain_spread},
          {"mocap_position_noise_m", to.mocap_position_noise},
          {"mocap_rotation_noise_rad", to.mocap_rotation_noise},
          {"seed", to.seed}};
}

std::vector<std::string> InputColumns() {
  std::vector<std::string> c{"t"};
  for (int i = 0; i < 12; ++i) c.push_back("u" + std::to_string(i));
  return c;
}

// OUT/<run>_log.csv, <run>_motive.csv and <run>_inputs.csv of every run that succeeded, each run into j["runs"]; whether all did.
bool WriteRunLogs(const std::vector<TwinRun>& runs, const std::vector<TwinLog>& logs,
                  const std::vector<double>& seconds, const std::filesystem::path& out,
                  nlohmann::json* j) {
  bool all_ok = true;
  for (size_t i = 0; i < runs.size(); ++i) {
    nlohmann::json r;
    r["name"] = runs[i].name;
    r["ok"] = logs[i].ok;
    r["duration_s"] = runs[i].options.duration;
    r["wall_seconds"] = seconds[i];
    if (!logs[i].ok) {
      r["error"] = logs[i].error;
      all_ok = false;
    } else {
      r["log"] = runs[i].name + "_log.csv";
      r["samples"] = logs[i].t.size();
      WriteCsv((out / (runs[i].name + "_log.csv")).string(), TwinLogColumns(),
               TwinLogTable(logs[i]));
      // What a lab records instead: the tracker's export and the controller's log.
      WriteLabMotiveExport((out / (runs[i].name + "_motive.csv")).string(), logs[i].t,
                           logs[i].frames);
      Eigen::MatrixXd inputs(logs[i].t.size(), 1 + logs[i].u.cols());
      inputs << logs[i].t, logs[i].u;
      WriteCsv((out / (runs[i].name + "_inputs.csv")).string(), InputColumns(), inputs);
      r["motive"] = runs[i].name + "_motive.csv";
      r["inputs"] = runs[i].name + "_inputs.csv";
    }
    (*j)["runs"].push_back(r);
  }
  return all_ok;
}

// True pole events, one CSV per set (and in j["pole_events"]).
void WritePoleEvents(const std::vector<PoleExperiment>& poles, const std::filesystem::path& out,
                     nlohmann::json* j) {
  for (const PoleExperiment& p : poles) {
    Eigen::MatrixXd ev(p.events.size(), 13);
    nlohmann::json je;
    for (size_t k = 0; k < p.events.size(); ++k) {
      const PoleEvent& e = p.events[k];
      ev.row(k) << e.segment, e.t_start, e.t_touch, e.t_release, e.t_end, e.direction.x(),
          e.direction.y(), e.direction.z(), e.target.x(), e.target.y(), e.target.z(),
          p.chambers[0], p.chambers[1];
      je.push_back({{"segment", e.segment}, {"t_start", e.t_start}, {"t_touch", e.t_touch},
                    {"t_release", e.t_release}, {"t_end", e.t_end},
                    {"direction", VecJson(e.direction)}, {"target_m", VecJson(e.target)}});
    }
    WriteCsv((out / (p.run.name + "_events.csv")).string(),
             {"segment", "t_start", "t_touch", "t_release", "t_end", "dir_x", "dir_y", "dir_z",
              "target_x", "target_y", "target_z", "chamber_a", "chamber_b"},
             ev);
    (*j)["pole_events"][p.run.name] = je;
  }
}

int Run() {
  ValidateFlags();
  const std::vector<std::string> experiments = Experiments();
  EnsureWritableDir(FLAGS_out);
  const std::filesystem::path out(FLAGS_out);

  TwinOptions to = FLAGS_nominal_truth ? TwinOptions::Nominal() : TwinOptions();
  to.seed = FLAGS_twin_seed;
  const Twin twin = MakeTwin(to);
  TwinProtocolOptions po;
  po.hold_time = FLAGS_hold_time;
  po.held_out_holds = FLAGS_held_out_holds;
  po.held_out_seed = FLAGS_held_out_seed;
  const Plan plan = PlanRuns(twin, po, experiments);

  const auto t_start = std::chrono::steady_clock::now();
  std::vector<double> seconds;
  const std::vector<TwinLog> logs = SimulateRuns(twin, plan.runs, &seconds);
  nlohmann::json j;
  j["twin"] = TwinJson(to);
  const bool all_ok = WriteRunLogs(plan.runs, logs, seconds, out, &j);
  WritePoleEvents(plan.poles, out, &j);
  WriteModelFile((out / "model.yaml").string(), twin.nominal);
  j["model"] = "model.yaml";
  WriteFileAtomic((out / "rigid_bodies.yaml").string(), FrameTableRigidBodyMap(3));
  j["rigid_bodies"] = "rigid_bodies.yaml";
  j["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");
  std::cout << "wrote " << plan.runs.size()
            << " log(s) with their Motive exports and controller logs, model.yaml (the nominal "
               "3-segment model), rigid_bodies.yaml, "
            << (plan.poles.empty() ? "" : "pole events, ") << "summary.json in " << out.string()
            << "\n";
  return all_ok ? 0 : 1;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_twin",
      "Simulate the digital twin of the paper's arm through the paper's protocol and write "
      "lab-style logs.\n"
      "  softdob_twin --experiments=training,table,pole --out=DIR\n"
      "Writes DIR/<run>_log.csv (t [s], q0..q8 [m] from motion capture, u0..u11 [Pa], true "
      "f_ext0..2 [N], p_ext0..2 [m], q_clean0..8 [m]), the same run as a lab records it: DIR/<run>_motive.csv "
      "(the noisy mocap as an OptiTrack Motive export, Y-up, mm; rigid bodies in "
      "DIR/rigid_bodies.yaml, for softdob_frames) and DIR/<run>_inputs.csv (t, u0..u11 [Pa], the "
      "controller's log), DIR/model.yaml (the nominal model), DIR/pole_set<k>_events.csv (true "
      "pushes) and DIR/summary.json.",
      softdob::Run);
}
