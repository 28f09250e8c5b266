#ifndef SOFTDOB_ESTIMATION_TWIN_SCENARIOS_H_
#define SOFTDOB_ESTIMATION_TWIN_SCENARIOS_H_

// The paper's experimental protocol (Sec. IV-B) on the digital twin (problems/twin.h).
// Chambers are numbered 1..4 as in the paper (chamber k sits at (k - 1) 90 deg from the
// local x axis, robot_model.h); "chamber k at p" means chamber k of every segment.
//  - Training: rest, each chamber 1..4 at 100 kPa, each neighbouring pair (1,2), (2,3),
//    (3,4), (4,1) at 100 kPa: 9 holds of hold_time each, pressure ramps of rise_time.
//  - Held-out: contact-free holds with the four chamber pressures drawn U(0, 100 kPa)
//    (seeded, the same in every segment, like the training patterns).
//  - Experiment 1 (table): chamber 2 at 50 kPa and at 75 kPa; a table edge (penalty
//    contact, MakeEdge along x) placed from the truth's static equilibria so that the
//    50 kPa posture clears it by half the distance between the two postures and the
//    75 kPa posture would penetrate it by as much.
//  - Experiment 2 (pole): two neighbouring chambers inflated at t = 0.205 s; from pole_start on,
//    while the observer is still converging, a horizontal pole (MakeMovingCylinder, axis
//    perpendicular to the push and to z) pushes the middle of segment 1, 2, 3, each twice
//    toward (+x, +y) and twice toward (+x, -y) (S_0), in seeded order, indenting by
//    pole_indentation; each push approaches, holds and retracts.
// All times in s, pressures in Pa, lengths in m.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "problems/twin.h"

namespace softdob {

struct TwinProtocolOptions {
  double hold_time = 12.0;     // [s] per training / held-out hold
  double rise_time = 0.5;      // [s] pressure ramps
  double pressure = 1e5;       // [Pa] training pressure (100 kPa)
  int held_out_holds = 8;
  uint64_t held_out_seed = 7;
  // Experiment 1.
  double table_duration = 20.0;     // [s] each run
  double table_stiffness = 2000.0;  // [N/m]
  double table_damping = 20.0;      // [N s/m]
  double table_edge_radius = 0.005; // [m]
  // Experiment 2.
  double pole_start = 0.405;        // [s] first push (off the sample grid, see .cc)
  double pole_approach = 0.3;       // [s] approach and retract times
  double pole_hold = 2.0;           // [s] contact hold
  double pole_gap = 3.5;            // [s] after retracting, before the next push
  double pole_indentation = 0.004;  // [m] past first touch
  double pole_radius = 0.01;        // [m]
  double pole_stiffness = 2000.0;   // [N/m]
  double pole_damping = 20.0;       // [N s/m]
  double pole_pressure = 1e5;       // [Pa] the two neighbouring chambers
  double sample_period = 0.01;      // [s] mocap 100 Hz
};

// 12 pressures with the given chambers (1..4, CHECKed) at p in every segment.
Eigen::VectorXd ChamberPressures(const std::vector<int>& chambers, double p);

// A piecewise-constant pressure program (holds with ramps) and its hold windows.
struct HoldProgram {
  std::vector<Eigen::VectorXd> pressures;  // one per hold (12)
  std::vector<double> start;               // hold start times [s]
  double hold_time = 0.0;
  double duration() const { return start.empty() ? 0.0 : start.back() + hold_time; }
};
HoldProgram TrainingProgram(const TwinProtocolOptions& o);
HoldProgram HeldOutProgram(const TwinProtocolOptions& o);
// A contact-free TwinRun of a program.
TwinRun MakeHoldRun(const std::string& name, const HoldProgram& program,
                    const TwinProtocolOptions& o, uint64_t mocap_seed);

// Experiment 1.
struct TableExperiment {
  TwinRun no_contact;  // chamber 2 at 50 kPa, edge present (not touched)
  TwinRun contact;     // chamber 2 at 75 kPa
  Eigen::Vector3d edge_point, edge_direction;
};
// Throws InputError (field "pressure") when the truth has no static equilibrium at 50 or
// 75 % of o.pressure, or its two postures coincide (no edge can separate them).
TableExperiment MakeTableExperiment(const Twin& twin, const TwinProtocolOptions& o);

// Experiment 2.
struct PoleEvent {
  int segment = 1;               // physical segment 1..3
  Eigen::Vector3d direction;     // unit push direction in S_0 ((1, +-1, 0)/sqrt 2)
  double t_touch = 0.0;          // [s] approach ends (nominal first contact before it)
  double t_release = 0.0;        // [s] retraction starts
  double t_start = 0.0;          // [s] approach starts
  double t_end = 0.0;            // [s] retraction ends
  Eigen::Vector3d target;        // pushed body point (truth equilibrium) [m]
};
struct PoleExperiment {
  TwinRun run;
  std::vector<PoleEvent> events;
  std::vector<int> chambers;     // the two inflated chambers (1..4)
};
// set_seed picks the chamber pair and the order of the 12 pushes (seed 0: chambers 1,2 and
// the order segment 1..3, (+,+,-,-) each). Throws InputError (field "pole_pressure") when
// the truth has no static equilibrium at o.pole_pressure.
PoleExperiment MakePoleExperiment(const Twin& twin, const TwinProtocolOptions& o,
                                  uint64_t set_seed);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_TWIN_SCENARIOS_H_
