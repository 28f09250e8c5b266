#include "problems/mujoco_protocol.h"

#include <glog/logging.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <random>
#include <thread>

#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/mocap_import.h"
#include "problems/model_io.h"

namespace softdob {
namespace {

// Streams of the evaluation seed (one per run, so adding a run changes no other).
enum Stream : uint64_t { kHolds = 1, kMotion = 2, kPushes = 3, kPole = 4, kTable = 5, kFastMotion = 8 };
// The motion-capture noise of a run is stream kMocap + (the run's stream) of the run's own
// seed (training, calibration or evaluation), so that a new seed redraws the noise too.
constexpr uint64_t kMocap = 100;
constexpr uint64_t kTableNoContact = 6, kTableContact = 7;  // their mocap streams only

std::mt19937_64 Rng(uint64_t seed, uint64_t stream) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                    static_cast<uint32_t>(stream)};
  return std::mt19937_64(seq);
}

uint64_t MocapSeed(uint64_t seed, uint64_t stream) { return Rng(seed, kMocap + stream)(); }

bool IsChambers(const Model& m) { return m.input_model == InputModel::kChambers; }

// Direction k = 1..4 at `scale` (module comment).
Eigen::VectorXd Direction(const Model& m, int k, double scale) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  const double phi = (k - 1) * M_PI / 2.0;
  for (int s = 0; s < m.num_segments(); ++s) {
    if (IsChambers(m)) {
      u[4 * s + k - 1] = scale;
    } else {
      u[2 * s] = scale * std::cos(phi);
      u[2 * s + 1] = scale * std::sin(phi);
    }
  }
  return u;
}

Eigen::VectorXd RandomInput(const Model& m, double max, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> U(IsChambers(m) ? 0.0 : -max, max);
  Eigen::VectorXd u(m.nu());
  for (int i = 0; i < m.nu(); ++i) u[i] = U(*rng);
  return u;
}

Eigen::Vector3d RandomUnit(std::mt19937_64* rng) {
  std::normal_distribution<double> N;
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(N(*rng), N(*rng), N(*rng));
  } while (v.norm() < 1e-6);
  return v.normalized();
}

// An input program: linear between knots, constant after the last one.
class Program {
 public:
  explicit Program(const Model& m) : current_(Eigen::VectorXd::Zero(m.nu())) {
    knots_.push_back({0.0, current_});
  }
  // Holds the current input until t, then moves to u over `ramp` s.
  void MoveTo(double t, const Eigen::VectorXd& u, double ramp) {
    CHECK_GE(t, knots_.back().first);
    knots_.push_back({t, current_});
    knots_.push_back({t + ramp, u});
    current_ = u;
  }
  Signal signal() const {
    const std::vector<std::pair<double, Eigen::VectorXd>> k = knots_;
    return [k](double t) -> Eigen::VectorXd {
      if (t >= k.back().first) return k.back().second;
      const auto it = std::upper_bound(k.begin(), k.end(), t,
                                       [](double x, const auto& knot) { return x < knot.first; });
      const auto& b = *it;
      const auto& a = *(it - 1);
      const double w = b.first > a.first ? (t - a.first) / (b.first - a.first) : 1.0;
      return (1.0 - w) * a.second + w * b.second;
    };
  }

 private:
  std::vector<std::pair<double, Eigen::VectorXd>> knots_;
  Eigen::VectorXd current_;
};

MujocoRun NewRun(const std::string& name, const MujocoProtocolOptions& o, uint64_t mocap_seed) {
  MujocoRun run;
  run.name = name;
  run.sample_period = o.sample_period;
  run.mocap_seed = mocap_seed;
  return run;
}

MujocoRun HoldRun(const Model& m, const MujocoProtocolOptions& o, const std::string& name,
                  const std::vector<Eigen::VectorXd>& inputs, double hold, uint64_t mocap_seed) {
  Program p(m);
  double t = o.settle_time;
  for (const Eigen::VectorXd& u : inputs) {
    p.MoveTo(t, u, o.rise_time);
    t += hold;
  }
  MujocoRun run = NewRun(name, o, mocap_seed);
  run.inputs = p.signal();
  run.duration = t;
  return run;
}

MujocoRun TrainingRun(const Model& m, const MujocoProtocolOptions& o) {
  std::vector<Eigen::VectorXd> inputs = {Eigen::VectorXd::Zero(m.nu())};
  for (int k = 1; k <= 4; ++k) inputs.push_back(Direction(m, k, o.input_max));
  for (int k = 1; k <= 4; ++k) {
    inputs.push_back(Direction(m, k, o.input_max) + Direction(m, k % 4 + 1, o.input_max));
  }
  std::mt19937_64 rng = Rng(o.training_seed, 0);
  for (int k = 0; k < o.training_random_holds; ++k) inputs.push_back(RandomInput(m, o.input_max, &rng));
  return HoldRun(m, o, "training", inputs, o.hold_time, MocapSeed(o.training_seed, 0));
}

MujocoRun RandomHoldRun(const Model& m, const MujocoProtocolOptions& o, const std::string& name,
                        uint64_t seed, uint64_t stream, int holds, double hold_time,
                        uint64_t mocap_seed) {
  std::mt19937_64 rng = Rng(seed, stream);
  std::vector<Eigen::VectorXd> inputs;
  for (int k = 0; k < holds; ++k) inputs.push_back(RandomInput(m, o.input_max, &rng));
  return HoldRun(m, o, name, inputs, hold_time, mocap_seed);
}

// Random steps and ramps over the full input range from t0 for `duration` s: each
// segment a step (rise_time / 5) or a ramp of 0.5-2 s, then 1-4 s at its input, every
// time divided by `speed` (1: the protocol's motion; 2: twice as fast). Returns the end
// time.
double AppendRandomMotion(const Model& m, const MujocoProtocolOptions& o, double t0,
                          double duration, std::mt19937_64* rng, Program* p, double speed = 1.0) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double t = t0;
  const double end = t0 + duration;
  while (t < end) {
    const bool step = U(*rng) < 0.5;
    const double ramp = (step ? o.rise_time / 5.0 : 0.5 + 1.5 * U(*rng)) / speed;
    p->MoveTo(t, RandomInput(m, o.input_max, rng), ramp);
    t += ramp + (1.0 + 3.0 * U(*rng)) / speed;
  }
  return end;
}

// `motion` (speed 1, stream kMotion) or `fast_motion` (speed 2, its own stream).
MujocoRun MotionRun(const Model& m, const MujocoProtocolOptions& o, bool fast) {
  const uint64_t stream = fast ? kFastMotion : kMotion;
  std::mt19937_64 rng = Rng(o.eval_seed, stream);
  Program p(m);
  const double end = AppendRandomMotion(m, o, o.settle_time, o.motion_duration, &rng, &p,
                                        fast ? 2.0 : 1.0);
  MujocoRun run = NewRun(fast ? "fast_motion" : "motion", o, MocapSeed(o.eval_seed, stream));
  run.inputs = p.signal();
  run.duration = end;
  return run;
}

// The calibration run: calibration_holds random holds (the noise term needs holds of
// 5 / gamma + 4 / gamma), then calibration_motion_duration s of random steps and ramps
// (the motion term of the covariance, estimate_covariance.h), all from calibration_seed.
MujocoRun CalibrationRun(const Model& m, const MujocoProtocolOptions& o) {
  std::mt19937_64 rng = Rng(o.calibration_seed, 0);
  Program p(m);
  double t = o.settle_time;
  for (int k = 0; k < o.calibration_holds; ++k) {
    p.MoveTo(t, RandomInput(m, o.input_max, &rng), o.rise_time);
    t += o.calibration_hold_time;
  }
  std::mt19937_64 motion_rng = Rng(o.calibration_seed, kMotion);
  t = AppendRandomMotion(m, o, t, o.calibration_motion_duration, &motion_rng, &p);
  MujocoRun run = NewRun("calibration", o, MocapSeed(o.calibration_seed, 0));
  run.inputs = p.signal();
  run.duration = t;
  return run;
}

MujocoRun PushRun(const Model& m, const MujocoProtocolOptions& o) {
  std::mt19937_64 rng = Rng(o.eval_seed, kPushes);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  MujocoRun run = NewRun("pushes", o, MocapSeed(o.eval_seed, kPushes));
  Program p(m);
  double t = o.settle_time;
  for (int k = 0; k < o.eval_pushes; ++k) {
    if (k % std::max(1, o.eval_pushes / o.push_postures) == 0) {
      p.MoveTo(t, RandomInput(m, o.input_max, &rng), o.rise_time);
      t += o.rise_time + o.settle_time;
    }
    PointPush push;
    push.segment = std::min(m.num_segments() - 1, static_cast<int>(U(rng) * m.num_segments()));
    push.s = 0.1 + 0.85 * U(rng);
    // An isotropic direction: the probe projects it on the plane normal to the backbone,
    // where its angle is then uniform (mujoco_twin.h, PointPush).
    push.direction = RandomUnit(&rng);
    push.force = o.push_force_min + (o.push_force_max - o.push_force_min) * U(rng);
    push.t_start = t;
    push.t_end = t + 1.0 + 3.0 * U(rng);
    push.ramp = 0.3;
    run.pushes.push_back(push);
    t = push.t_end + o.settle_time * (1.0 + 0.5 * U(rng));
  }
  run.inputs = p.signal();
  run.duration = t;
  return run;
}

// The pole run's stream and its first draw, the held posture's input.
std::mt19937_64 PoleStream(const Model& m, const MujocoProtocolOptions& o, Eigen::VectorXd* u) {
  std::mt19937_64 rng = Rng(o.eval_seed, kPole);
  *u = RandomInput(m, o.input_max, &rng);
  return rng;
}

MujocoRun PoleRun(const MujocoTwin& twin, const MujocoProtocolOptions& o) {
  const Model& m = twin.nominal();
  Eigen::VectorXd u;
  std::mt19937_64 rng = PoleStream(m, o, &u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  MujocoRun run = NewRun("pole", o, MocapSeed(o.eval_seed, kPole));
  Program p(m);
  p.MoveTo(o.settle_time, u, o.rise_time);
  double t = o.settle_time + o.rise_time + o.settle_time;
  constexpr double kClearance = 0.02;  // [m] the pole starts this far from the surface
  const MujocoTwin::Rest rest = twin.SettleAt(u, 2.0 * o.settle_time);
  for (int k = 0; k < o.pole_pushes; ++k) {
    const int seg = std::min(m.num_segments() - 1, static_cast<int>(U(rng) * m.num_segments()));
    const double s = 0.1 + 0.85 * U(rng);
    Eigen::Vector3d point, tangent;
    twin.BodyPointAtRest(rest, seg, s, &point, &tangent);
    Eigen::Vector3d dir = RandomUnit(&rng);
    dir = (dir - dir.dot(tangent) * tangent).normalized();
    PoleMove pole;
    pole.direction = dir;
    pole.axis = tangent.cross(dir).normalized();
    const double reach = m.segments[seg].radius + pole.radius;
    pole.p_start = point - dir * (reach + kClearance);
    pole.travel = kClearance + o.pole_indentation;
    pole.force_cap = o.push_force_max;
    pole.t_start = t;
    pole.t_end = t + 2 * pole.approach + 1.0 + 3.0 * U(rng);
    run.poles.push_back(pole);
    t = pole.t_end + o.settle_time * (1.0 + 0.5 * U(rng));
  }
  run.inputs = p.signal();
  run.duration = t;
  return run;
}

}  // namespace

TablePlan DrawTablePlan(const MujocoProtocolOptions& o) {
  std::mt19937_64 rng = Rng(o.eval_seed, kTable);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  TablePlan plan;
  plan.direction = 1 + std::min(3, static_cast<int>(4.0 * U(rng)));
  plan.clear_fraction = 0.4 + 0.2 * U(rng);
  plan.contact_fraction = plan.clear_fraction + 0.2 + 0.1 * U(rng);
  return plan;
}

namespace {

// A table run's input: the plan's direction at its clear or its contact fraction.
Eigen::VectorXd TableInput(const Model& m, const MujocoProtocolOptions& o, bool contact) {
  const TablePlan plan = DrawTablePlan(o);
  return Direction(m, plan.direction,
                   (contact ? plan.contact_fraction : plan.clear_fraction) * o.input_max);
}

// Direction k at the plan's clear fraction of input_max (no contact) or its contact
// fraction (contact) against a table whose face lies midway between the two tip postures,
// normal along the tip's displacement; k and the fractions from the evaluation seed.
MujocoRun TableRun(const MujocoTwin& twin, const MujocoProtocolOptions& o, bool contact) {
  const Model& m = twin.nominal();
  const Eigen::VectorXd u_clear = TableInput(m, o, false);
  const Eigen::VectorXd u_touch = TableInput(m, o, true);
  const Eigen::Vector3d p_clear = twin.SettleAt(u_clear, 2.0 * o.settle_time).frame_origins.back();
  const Eigen::Vector3d p_touch = twin.SettleAt(u_touch, 2.0 * o.settle_time).frame_origins.back();
  const Eigen::Vector3d n = (p_clear - p_touch).normalized();  // the face's outward normal
  BoxObstacle box;
  Eigen::Matrix3d R;
  R.col(2) = n;
  R.col(0) = n.unitOrthogonal();
  R.col(1) = n.cross(R.col(0));
  box.R = R;
  // The arm's surface faces the table a radius before its axis: the face sits midway
  // between the two surface points, so the clear input clears it and the contact input
  // would pass it by as much.
  const double r = m.segments.back().radius;
  box.center = 0.5 * (p_clear + p_touch) - n * (r + kTableHalfSize.z());
  box.t_appear = 0.5 * o.settle_time;  // the arm starts straight: a sagging arm may cross it
  MujocoRun run = HoldRun(m, o, contact ? "table_contact" : "table_no_contact",
                          {contact ? u_touch : u_clear}, 20.0,
                          MocapSeed(o.eval_seed, contact ? kTableContact : kTableNoContact));
  run.boxes = {box};
  return run;
}

}  // namespace

std::string MujocoProtocolOptions::Validate() const {
  if (!(input_max > 0)) return "input_max must be positive";
  if (!(push_force_min > 0 && push_force_max >= push_force_min)) {
    return "push_force must be 0 < min <= max";
  }
  if (!(pole_indentation > 0)) return "pole_indentation must be positive";
  if (!(settle_time > 0 && hold_time > 0 && rise_time >= 0 && calibration_hold_time > 0 &&
        eval_hold_time > 0 && motion_duration > 0 && calibration_motion_duration >= 0)) {
    return "times must be positive";
  }
  if (eval_pushes < 1 || push_postures < 1 || pole_pushes < 1 || eval_holds < 1 ||
      calibration_holds < 1 || training_random_holds < 0) {
    return "counts must be positive";
  }
  if (training_seed == calibration_seed || training_seed == eval_seed ||
      calibration_seed == eval_seed) {
    return "training, calibration and evaluation seeds must differ";
  }
  return "";
}

MujocoProtocolOptions MujocoProtocolOptions::Quick() const {
  MujocoProtocolOptions q = *this;
  q.eval_pushes = 12;
  q.push_postures = 3;
  q.pole_pushes = 3;
  q.eval_holds = 4;
  q.calibration_holds = 6;
  q.motion_duration = 60.0;
  q.calibration_motion_duration = 40.0;
  return q;
}

MujocoProtocolOptions ReadMujocoProtocolOptions(const std::string& model_path) {
  MujocoProtocolOptions o;
  YAML::Node root;
  try {
    root = YAML::LoadFile(model_path);
  } catch (const YAML::Exception& e) {
    throw InputError(model_path, e.mark.line + 1, "", e.what());
  }
  const YAML::Node e = root["evaluation"];
  if (!e) return o;
  auto number = [&](const YAML::Node& n, const std::string& field) {
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(model_path, n.Mark().line + 1, "evaluation." + field, "expected a number");
    }
  };
  for (const auto& kv : e) {
    const std::string key = kv.first.as<std::string>();
    const int line = kv.first.Mark().line + 1;
    if (key == "input_max") {
      o.input_max = number(kv.second, key);
    } else if (key == "push_force") {
      if (!kv.second.IsSequence() || kv.second.size() != 2) {
        throw InputError(model_path, line, "evaluation.push_force", "expected [min, max] in N");
      }
      o.push_force_min = number(kv.second[0], key);
      o.push_force_max = number(kv.second[1], key);
    } else if (key == "pole_indentation") {
      o.pole_indentation = number(kv.second, key);
    } else if (key == "settle_time") {
      o.settle_time = number(kv.second, key);
    } else {
      throw InputError(model_path, line, "evaluation." + key, "unknown key");
    }
  }
  const std::string err = o.Validate();
  if (!err.empty()) throw InputError(model_path, e.Mark().line + 1, "evaluation", err);
  return o;
}

std::vector<uint64_t> EvaluationSeeds() { return {1666, 8205, 9163}; }
std::vector<uint64_t> TuningSeeds() { return {303, 404, 505}; }

std::vector<Eigen::VectorXd> HeldInputs(const MujocoTwin& twin, const MujocoProtocolOptions& o,
                                        const std::string& name) {
  const Model& m = twin.nominal();
  // The pole's and the tables' inputs without the settling their runs simulate to place
  // the obstacles (the runs draw them by the same functions).
  if (name == "pole") {
    Eigen::VectorXd u;
    PoleStream(m, o, &u);
    return {u};
  }
  if (name == "table_no_contact" || name == "table_contact") {
    return {TableInput(m, o, name == "table_contact")};
  }
  const MujocoRun run = MakeMujocoExperiment(twin, o, name);
  std::vector<double> times;  // a time inside each held posture, after its ramp
  if (name == "training" || name == "holds") {
    const int holds = name == "holds" ? o.eval_holds : 9 + o.training_random_holds;
    const double hold = name == "holds" ? o.eval_hold_time : o.hold_time;
    for (int k = 0; k < holds; ++k) times.push_back(o.settle_time + (k + 0.75) * hold);
  } else if (name == "pushes") {
    for (const PointPush& p : run.pushes) times.push_back(p.t_start);
  } else {
    LOG(FATAL) << "run " << name << " holds no posture";
  }
  std::vector<Eigen::VectorXd> inputs;
  for (double t : times) {
    const Eigen::VectorXd u = run.inputs(t);
    // A posture's pushes repeat its input (up to the interpolation's round-off).
    if (inputs.empty() || (inputs.back() - u).norm() > 1e-9 * o.input_max) inputs.push_back(u);
  }
  return inputs;
}

std::vector<std::string> MujocoExperimentNames() {
  return {"training", "calibration", "holds", "motion", "pushes", "pole",
          "table_no_contact", "table_contact", "fast_motion"};
}

MujocoRun MakeMujocoExperiment(const MujocoTwin& twin, const MujocoProtocolOptions& o,
                               const std::string& name) {
  const Model& m = twin.nominal();
  if (name == "training") return TrainingRun(m, o);
  if (name == "calibration") {
    return CalibrationRun(m, o);
  }
  if (name == "holds") {
    return RandomHoldRun(m, o, name, o.eval_seed, kHolds, o.eval_holds, o.eval_hold_time,
                         MocapSeed(o.eval_seed, kHolds));
  }
  if (name == "motion") return MotionRun(m, o, false);
  if (name == "fast_motion") return MotionRun(m, o, true);
  if (name == "pushes") return PushRun(m, o);
  if (name == "pole") return PoleRun(twin, o);
  if (name == "table_no_contact") return TableRun(twin, o, false);
  if (name == "table_contact") return TableRun(twin, o, true);
  LOG(FATAL) << "unknown experiment " << name;
}

std::vector<MujocoRunSummary> WriteMujocoExperiments(const MujocoTwin& twin,
                                                     const MujocoProtocolOptions& o,
                                                     const std::vector<std::string>& names,
                                                     const std::string& dir, int threads) {
  const std::filesystem::path out(dir);
  const Model& m = twin.nominal();
  std::vector<MujocoRunSummary> summary(names.size());
  std::vector<std::string> errors(names.size());
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next.fetch_add(1); i < names.size(); i = next.fetch_add(1)) {
      const MujocoRun run = MakeMujocoExperiment(twin, o, names[i]);
      const MujocoLog log = twin.Simulate(run);
      if (!log.ok) {
        errors[i] = log.error;
        continue;
      }
      WriteCsv((out / (run.name + "_log.csv")).string(), MujocoLogColumns(m), MujocoLogTable(log));
      WriteCsv((out / (run.name + "_frames.csv")).string(), MujocoFrameColumns(m.num_segments()),
               MujocoFrameTable(log));
      WriteLabMotiveExport((out / (run.name + "_motive.csv")).string(), log.t, log.frames);
      WriteCsv((out / (run.name + "_contacts.csv")).string(), MujocoContactColumns(),
               MujocoContactTable(log.contacts));
      MujocoRunSummary& r = summary[i];
      r.name = run.name;
      r.samples = static_cast<int>(log.t.size());
      r.contacts = static_cast<int>(log.contacts.size());
      r.duration = run.duration;
      r.wall_seconds = log.wall_seconds;
      r.cpu_seconds = log.cpu_seconds;
      r.realtime_factor = log.realtime_factor;
      r.energy_error = log.energy_error;
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::max(1, threads); ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  for (size_t i = 0; i < names.size(); ++i) {
    if (!errors[i].empty()) throw InputError("", 0, names[i], errors[i]);
  }
  WriteModelFile((out / "model.yaml").string(), m);
  WriteFileAtomic((out / "twin.xml").string(), twin.mjcf());
  WriteFileAtomic((out / "rigid_bodies.yaml").string(), FrameTableRigidBodyMap(m.num_segments()));
  return summary;
}

}  // namespace softdob
