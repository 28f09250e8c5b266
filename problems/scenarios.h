#ifndef SOFTDOB_PROBLEMS_SCENARIOS_H_
#define SOFTDOB_PROBLEMS_SCENARIOS_H_

// The paper's simulation experiments (Sec. III-C) as scenarios, and a registry by name for
// softdob_simulate.
//
// The paper does not give the radius d nor the direction of gravity. We use d = 0.1 m and
// a hanging arm (gravity from base toward tip, +z of S_0): with the paper's K = D = 3 I and
// u = [0.05, -0.05] N m per segment this gives bending up to about 2 rad and a lightly
// damped transient, so there is cross-talk from dynamic forces for eq. (12) to reject.
// d <= 0.05 m gives bending of tens of radians, d >= 0.2 m an overdamped, nearly static
// response (docs/model.md, The paper's simulated robot).

#include <string>
#include <vector>

#include "problems/simulator.h"

namespace softdob {

// The paper's simulated robot: 3 segments, L0 = 0.1 m, 0.1 kg, d = 0.1 m, K = D = 3 I,
// paired torques, hanging under gravity 9.81 m/s^2.
Model MakePaperSimulationModel();

// Simulation 1: u = [0.05, -0.05] N m per segment, a step at t = 0; tau_ext (nq) a step at
// t_contact. The paper's nominal tau_ext is [-0.25, 0.25] per segment.
Scenario MakeSimulation1(const Eigen::VectorXd& tau_ext, double t_contact = 15.0,
                         double duration = 30.0);
Eigen::VectorXd Simulation1NominalLoad();

// Simulation 2: the same u; a Cartesian force (S_0, N) at the middle of segment 2 (index
// 1), a step at t_contact. The paper's nominal force is [1, 0, 0] N.
Scenario MakeSimulation2(const Eigen::Vector3d& force, double t_contact = 15.0,
                         double duration = 30.0);

struct ScenarioInfo {
  std::string name;
  std::string description;
};
std::vector<ScenarioInfo> ListScenarios();
// Throws InputError naming the unknown scenario and the known ones.
Scenario MakeScenario(const std::string& name);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_SCENARIOS_H_
