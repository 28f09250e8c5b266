#ifndef SOFTDOB_BENCHMARKS_IDENTIFICATION_COST_RATIO_H_
#define SOFTDOB_BENCHMARKS_IDENTIFICATION_COST_RATIO_H_
// Issue 21's cost target, shared by identification_benchmark (BM_FullDynamicsCostRatio) and
// softdob_reproduce's ident group (ident.full_dynamics_cost_ratio.<arm>): the full-dynamics
// fit (statics + damping on model (1), the integrator chosen automatically) against the
// model (2) fit (statics + damping on model (2)) of the same log, from the same initial
// model, in CPU time of the calling thread (clock_gettime(CLOCK_THREAD_CPUTIME_ID); both
// fits run on that one thread, num_threads = 1), so the ratio does not depend on what else
// runs on a shared machine, as wall time would. It still depends on the machine (cache,
// vector units, compiler): the two fits stress it differently.
//
// Arms: the paper's (MakePaperArmModel, 3 segments, 9 coordinates, 12 chambers), simulated
// by the full model (1) under `steps` random pressure steps (seed 6) held 3 s each, 100 Hz,
// 0.1 mm seeded noise on q (20 steps: 60 s), initial model stiffness x 0.5 and damping
// 250 N s/m, stiffness per segment, rest threshold 1 mm; and the soft MuJoCo arm
// (data/models/soft_arm.yaml) on its protocol's training run (problems/mujoco_protocol.h:
// the 9 fixed holds of 12 s after 8 s of settling; `holds` < 9 ends the run after that
// many), mocap seed 1, rest threshold 2 mm, identification's defaults otherwise.
#include <time.h>

#include <random>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "identification/identify.h"
#include "problems/model_io.h"
#include "problems/mujoco_protocol.h"
#include "problems/mujoco_twin.h"
#include "problems/scenarios.h"
#include "problems/signals.h"
#include "problems/simulator.h"
#include "problems/twin.h"

namespace softdob::cost_ratio {

inline double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// The paper's arm under `steps` random pressure steps of 3 s (module comment).
inline IdentLog PaperArmStepLog(int steps) {
  const Model arm = MakePaperArmModel();
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> pressure(0.0, 1e5);
  std::vector<double> times;
  std::vector<Eigen::VectorXd> values;
  for (int s = 0; s < steps; ++s) {
    Eigen::VectorXd u(12);
    for (int j = 0; j < 12; ++j) u[j] = pressure(rng);
    times.push_back(3.0 * s);
    values.push_back(u);
  }
  Scenario sc;
  sc.name = "ident_arm_steps";
  sc.model = arm;
  sc.input = SequenceSignal(times, values);
  sc.breakpoints = times;
  sc.options.duration = 3.0 * steps;
  sc.options.sample_period = 0.01;
  const SimulationLog sim = Simulate(sc);
  CHECK(sim.ok) << sim.error;
  IdentLog l;
  l.name = "arm" + std::to_string(3 * steps) + "s";
  l.t = sim.t;
  l.q = sim.q_true;
  l.u = sim.u;
  std::normal_distribution<double> noise(0.0, 1e-4);
  for (int i = 0; i < l.q.rows(); ++i) {
    for (int j = 0; j < l.q.cols(); ++j) l.q(i, j) += noise(rng);
  }
  return l;
}

struct Case {
  std::string arm;
  Model initial;
  IdentLog log;
  IdentificationOptions options;
};

inline Case PaperArmCase(const IdentLog& log) {
  Case c;
  c.arm = "paper_arm";
  c.initial = MakePaperArmModel();
  c.initial.stiffness *= 0.5;
  c.initial.damping = 250.0 * Eigen::MatrixXd::Identity(9, 9);
  c.log = log;
  c.options.stiffness = StiffnessParametrisation::kPerSegment;
  c.options.rest.q_threshold = 1e-3;
  return c;
}

// `model_file`: data/models/soft_arm.yaml.
inline Case SoftArmCase(const std::string& model_file, int holds = 9) {
  Case c;
  c.arm = "soft_arm";
  c.initial = ReadModelFile(model_file);
  const MujocoTwin twin(c.initial, ReadMujocoTruthOptions(model_file, c.initial.num_segments()));
  const MujocoProtocolOptions protocol = ReadMujocoProtocolOptions(model_file);
  MujocoRun run = MakeMujocoExperiment(twin, protocol, "training");
  if (holds < 9) run.duration = protocol.settle_time + holds * protocol.hold_time;
  run.mocap_seed = 1;
  const MujocoLog sim = twin.Simulate(run);
  CHECK(sim.ok) << sim.error;
  c.log.name = "soft arm training";
  c.log.t = sim.t;
  c.log.q = sim.q;
  c.log.u = sim.u;
  c.options.rest.q_threshold = 2e-3;
  return c;
}

struct Measurement {
  double model2_cpu_s = 0, full_cpu_s = 0;
  IdentificationResult model2, full;
  double ratio() const { return full_cpu_s / model2_cpu_s; }
};

// Both fits of the case, model (2) first, on the calling thread; full_refresh >= 0: the
// full fit's sensitivity_refresh (identify.h) instead of the case's.
inline Measurement Measure(const Case& c, int full_refresh = -1) {
  Measurement m;
  IdentificationOptions o = c.options;
  o.num_threads = 1;
  o.full_dynamics = false;
  const double t0 = ThreadCpuSeconds();
  m.model2 = Identify(c.initial, {c.log}, o);
  const double t1 = ThreadCpuSeconds();
  o.full_dynamics = true;
  if (full_refresh >= 0) o.sensitivity_refresh = full_refresh;
  m.full = Identify(c.initial, {c.log}, o);
  const double t2 = ThreadCpuSeconds();
  m.model2_cpu_s = t1 - t0;
  m.full_cpu_s = t2 - t1;
  return m;
}

}  // namespace softdob::cost_ratio

#endif  // SOFTDOB_BENCHMARKS_IDENTIFICATION_COST_RATIO_H_
