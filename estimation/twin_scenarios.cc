#include "estimation/twin_scenarios.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "problems/contact.h"
#include "problems/errors.h"
#include "problems/kinematics.h"
#include "problems/signals.h"
#include "problems/statics.h"

namespace softdob {
namespace {

// Body point of the truth at its static equilibrium for the 12 pressures p: the frame at
// the end of physical segment `segment` (1..3), or halfway along it when `middle`. Throws
// InputError (field `field`, the option that set p) when the equilibrium is not found.
Eigen::Vector3d TruthEquilibriumPoint(const Twin& twin, const Eigen::VectorXd& p, int segment,
                                      bool middle, const std::string& field) {
  const StaticSolution sol = SolveStaticEquilibrium(twin.truth, twin.input_map * p);
  if (!sol.converged) {
    std::ostringstream s;
    s << "no static equilibrium of the twin's truth at " << p.maxCoeff() << " Pa: "
      << sol.message;
    throw InputError("", 0, field, s.str());
  }
  Kinematics kin;
  CalcKinematics(twin.truth, sol.q, &kin);
  const int end = twin.truth_frame_of(segment);
  if (!middle) return kin.o[end];
  const int begin = twin.truth_frame_of(segment - 1);
  const int n = end - begin;
  if (n % 2 == 0) return kin.o[begin + n / 2];
  // Odd number of sub-segments: the middle of the middle sub-segment.
  return CalcBodyPoint(twin.truth, sol.q, kin, begin + n / 2, 0.5);
}

Signal HoldSignal(const HoldProgram& program, double ramp) {
  return SequenceSignal(program.start, program.pressures, ramp);
}

}  // namespace

Eigen::VectorXd ChamberPressures(const std::vector<int>& chambers, double p) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(12);
  for (int c : chambers) {
    CHECK(c >= 1 && c <= 4) << "chamber " << c;
    for (int s = 0; s < 3; ++s) u[4 * s + c - 1] = p;
  }
  return u;
}

HoldProgram TrainingProgram(const TwinProtocolOptions& o) {
  HoldProgram h;
  h.hold_time = o.hold_time;
  h.pressures.push_back(ChamberPressures({}, 0.0));
  for (int c = 1; c <= 4; ++c) h.pressures.push_back(ChamberPressures({c}, o.pressure));
  for (int c = 1; c <= 4; ++c) {
    h.pressures.push_back(ChamberPressures({c, c % 4 + 1}, o.pressure));
  }
  for (size_t k = 0; k < h.pressures.size(); ++k) h.start.push_back(k * o.hold_time);
  return h;
}

HoldProgram HeldOutProgram(const TwinProtocolOptions& o) {
  HoldProgram h;
  h.hold_time = o.hold_time;
  std::mt19937_64 rng(o.held_out_seed);
  std::uniform_real_distribution<double> U(0.0, o.pressure);
  for (int k = 0; k < o.held_out_holds; ++k) {
    Eigen::VectorXd p = Eigen::VectorXd::Zero(12);
    for (int c = 0; c < 4; ++c) {
      const double v = U(rng);
      for (int s = 0; s < 3; ++s) p[4 * s + c] = v;
    }
    h.pressures.push_back(p);
    h.start.push_back(k * o.hold_time);
  }
  return h;
}

TwinRun MakeHoldRun(const std::string& name, const HoldProgram& program,
                    const TwinProtocolOptions& o, uint64_t mocap_seed) {
  TwinRun run;
  run.name = name;
  run.pressures = HoldSignal(program, o.rise_time);
  for (size_t k = 1; k < program.start.size(); ++k) {
    run.breakpoints.push_back(program.start[k]);
    run.breakpoints.push_back(program.start[k] + o.rise_time);
  }
  run.options.duration = program.duration();
  run.options.sample_period = o.sample_period;
  run.mocap_seed = mocap_seed;
  return run;
}

TableExperiment MakeTableExperiment(const Twin& twin, const TwinProtocolOptions& o) {
  const Eigen::VectorXd p50 = ChamberPressures({2}, 0.5 * o.pressure);
  const Eigen::VectorXd p75 = ChamberPressures({2}, 0.75 * o.pressure);
  const Eigen::Vector3d a = TruthEquilibriumPoint(twin, p50, 3, false, "pressure");
  const Eigen::Vector3d b = TruthEquilibriumPoint(twin, p75, 3, false, "pressure");
  TableExperiment e;
  e.edge_direction = Eigen::Vector3d::UnitX();
  Eigen::Vector3d n = b - a;
  n.x() = 0.0;
  if (!(n.norm() > 1e-6)) {
    std::ostringstream s;
    s << "the twin's postures with chamber 2 at 50 % and 75 % of " << o.pressure
      << " Pa coincide (no table edge between them): raise it";
    throw InputError("", 0, "pressure", s.str());
  }
  n.normalize();
  PenaltyContact c;
  c.stiffness = o.table_stiffness;
  c.damping = o.table_damping;
  // Edge axis beyond the midpoint by the edge and body radii: clearance |b - a|/2 at 50 kPa.
  e.edge_point = 0.5 * (a + b) + n * (o.table_edge_radius + c.body_radius);
  c.obstacle = MakeEdge(e.edge_point, e.edge_direction, o.table_edge_radius);
  for (int k = 0; k < 2; ++k) {
    TwinRun& run = k == 0 ? e.no_contact : e.contact;
    const Eigen::VectorXd& p = k == 0 ? p50 : p75;
    run.name = k == 0 ? "table_50kPa" : "table_75kPa";
    run.pressures = RampSignal(1.0, 1.0 + o.rise_time, Eigen::VectorXd::Zero(12), p);
    run.breakpoints = {1.0, 1.0 + o.rise_time};
    run.contacts = {c};
    run.options.duration = o.table_duration;
    run.options.sample_period = o.sample_period;
    run.mocap_seed = 11 + k;
  }
  return e;
}

PoleExperiment MakePoleExperiment(const Twin& twin, const TwinProtocolOptions& o,
                                  uint64_t set_seed) {
  PoleExperiment e;
  std::mt19937_64 rng(set_seed);
  const int first = set_seed == 0 ? 1 : static_cast<int>(rng() % 4) + 1;
  e.chambers = {first, first % 4 + 1};
  const Eigen::VectorXd p = ChamberPressures(e.chambers, o.pole_pressure);
  const double s2 = std::sqrt(0.5);
  std::vector<std::pair<int, int>> order;  // (segment, sign of y)
  for (int seg = 1; seg <= 3; ++seg) {
    for (int sign : {1, 1, -1, -1}) order.emplace_back(seg, sign);
  }
  if (set_seed != 0) std::shuffle(order.begin(), order.end(), rng);
  const double body_radius = PenaltyContact().body_radius;
  // One pole per push direction (two penalty contacts in all, so the simulator evaluates
  // 2 obstacles, not 12): its axis is horizontal and perpendicular to the push; between
  // its pushes it is parked 1 m away.
  struct Stroke {
    PoleEvent ev;
    Eigen::Vector3d far, in, parked;
  };
  std::vector<Stroke> strokes;
  double t = o.pole_start;
  for (const auto& [seg, sign] : order) {
    Stroke k;
    PoleEvent& ev = k.ev;
    ev.segment = seg;
    ev.direction = Eigen::Vector3d(s2, sign * s2, 0.0);
    ev.target = TruthEquilibriumPoint(twin, p, seg, true, "pole_pressure");
    ev.t_start = t;
    ev.t_touch = t + o.pole_approach;
    ev.t_release = ev.t_touch + o.pole_hold;
    ev.t_end = ev.t_release + o.pole_approach;
    t = ev.t_end + o.pole_gap;
    // Pole axis positions: surfaces 1 cm apart (far), indented by pole_indentation (in).
    const Eigen::Vector3d touch = ev.target - ev.direction * (o.pole_radius + body_radius);
    k.far = touch - 0.01 * ev.direction;
    k.in = touch + o.pole_indentation * ev.direction;
    k.parked = touch - 1.0 * ev.direction;
    strokes.push_back(k);
    for (double b : {ev.t_start, ev.t_touch, ev.t_release, ev.t_end}) e.run.breakpoints.push_back(b);
    e.events.push_back(ev);
  }
  for (int sign : {1, -1}) {
    std::vector<Stroke> mine;
    for (const Stroke& k : strokes) {
      if (k.ev.direction.y() * sign > 0) mine.push_back(k);
    }
    if (mine.empty()) continue;
    auto center = [mine](double time) -> Eigen::Vector3d {
      for (const Stroke& k : mine) {
        const PoleEvent& w = k.ev;
        if (time <= w.t_start || time >= w.t_end) continue;
        if (time < w.t_touch) {
          return k.far + (time - w.t_start) / (w.t_touch - w.t_start) * (k.in - k.far);
        }
        if (time <= w.t_release) return k.in;
        return k.in + (time - w.t_release) / (w.t_end - w.t_release) * (k.far - k.in);
      }
      // Parked: behind the next (or last) stroke's start.
      for (const Stroke& k : mine) {
        if (time <= k.ev.t_start) return k.parked;
      }
      return mine.back().parked;
    };
    const Eigen::Vector3d axis =
        Eigen::Vector3d::UnitZ().cross(mine[0].ev.direction).normalized();
    PenaltyContact c;
    c.obstacle = MakeMovingCylinder(center, axis, o.pole_radius);
    c.stiffness = o.pole_stiffness;
    c.damping = o.pole_damping;
    e.run.contacts.push_back(c);
  }
  e.run.name = "pole_set" + std::to_string(set_seed);
  // Inflation ramp at t = 0.205 s; the first push starts while the observer still
  // converges. Event times sit half a sample off the 100 Hz grid: a breakpoint within
  // rounding of a sample time (0.2 + 0.5 vs 70 * 0.01) stops CVODE with CV_TOO_CLOSE.
  const double t_inflate = 0.205;
  e.run.pressures = RampSignal(t_inflate, t_inflate + o.rise_time, Eigen::VectorXd::Zero(12), p);
  e.run.breakpoints.push_back(t_inflate);
  e.run.breakpoints.push_back(t_inflate + o.rise_time);
  // Sorted, without near-duplicates (the integrator cannot restart within a few us).
  std::sort(e.run.breakpoints.begin(), e.run.breakpoints.end());
  e.run.breakpoints.erase(
      std::unique(e.run.breakpoints.begin(), e.run.breakpoints.end(),
                  [](double a, double b) { return std::abs(a - b) < 1e-6; }),
      e.run.breakpoints.end());
  e.run.options.duration = t;
  e.run.options.sample_period = o.sample_period;
  e.run.mocap_seed = 100 + set_seed;
  return e;
}

}  // namespace softdob
