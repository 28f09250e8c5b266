#include "problems/scenarios.h"

#include <sstream>

#include "problems/dynamics.h"
#include "problems/errors.h"

namespace softdob {
namespace {

constexpr double kPaperContactTime = 15.0;  // [s], the paper's tau_ext step time

Eigen::VectorXd PaperInput(int n) {
  Eigen::VectorXd u(2 * n);
  for (int i = 0; i < n; ++i) u.segment<2>(2 * i) << 0.05, -0.05;  // [N m]
  return u;
}

}  // namespace

Model MakePaperSimulationModel() {
  Model m;
  m.name = "paper_simulation";
  // 3 segments, L0 = 0.1 m, 0.1 kg uniformly distributed (Sec. III-C); d = 0.1 m is our
  // choice (not given by the paper), see scenarios.h.
  for (int i = 0; i < 3; ++i) m.segments.push_back({0.1, 0.1, 0.1, false});
  m.stiffness = 3.0 * Eigen::MatrixXd::Identity(6, 6);  // K = 3 I [N/m]
  m.damping = 3.0 * Eigen::MatrixXd::Identity(6, 6);    // D = 3 I [N s/m]
  m.gravity = Eigen::Vector3d(0, 0, 9.81);               // hanging: base toward tip
  m.input_model = InputModel::kPairedTorques;
  ChooseQuadrature(&m);
  return m;
}

Eigen::VectorXd Simulation1NominalLoad() {
  Eigen::VectorXd tau(6);
  for (int i = 0; i < 3; ++i) tau.segment<2>(2 * i) << -0.25, 0.25;  // [N]
  return tau;
}

Scenario MakeSimulation1(const Eigen::VectorXd& tau_ext, double t_contact, double duration) {
  Scenario sc;
  sc.name = "sim1";
  sc.description =
      "Paper Simulation 1: u = [0.05, -0.05] N m per segment from t = 0, a configuration-space "
      "load step at t = 15 s";
  sc.model = MakePaperSimulationModel();
  CHECK_EQ(tau_ext.size(), sc.model.nq());
  const Eigen::VectorXd u = PaperInput(3);
  sc.input = [u](double) { return u; };
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(tau_ext.size());
  sc.tau_ext = [tau_ext, zero, t_contact](double t) { return t >= t_contact ? tau_ext : zero; };
  sc.breakpoints = {t_contact};
  sc.options.duration = duration;
  return sc;
}

Scenario MakeSimulation2(const Eigen::Vector3d& force, double t_contact, double duration) {
  Scenario sc;
  sc.name = "sim2";
  sc.description =
      "Paper Simulation 2: u as in Simulation 1, a Cartesian force step (S_0) at the middle of "
      "segment 2 at t = 15 s";
  sc.model = MakePaperSimulationModel();
  const Eigen::VectorXd u = PaperInput(3);
  sc.input = [u](double) { return u; };
  sc.point_loads.push_back({1, 0.5, [force, t_contact](double t) {
                              return t >= t_contact ? force : Eigen::Vector3d::Zero().eval();
                            }});
  sc.breakpoints = {t_contact};
  sc.options.duration = duration;
  return sc;
}

std::vector<ScenarioInfo> ListScenarios() {
  return {
      {"sim1", "Paper Simulation 1 (tau_ext = [-0.25, 0.25] per segment at 15 s), 30 s"},
      {"sim2", "Paper Simulation 2 (force [1, 0, 0] N at the middle of segment 2 at 15 s), 30 s"},
      {"sim1_free", "Simulation 1 input without any external load, 30 s"},
  };
}

Scenario MakeScenario(const std::string& name) {
  if (name == "sim1") return MakeSimulation1(Simulation1NominalLoad(), kPaperContactTime);
  if (name == "sim2") return MakeSimulation2(Eigen::Vector3d(1, 0, 0), kPaperContactTime);
  if (name == "sim1_free") {
    Scenario sc = MakeSimulation1(Eigen::VectorXd::Zero(6), kPaperContactTime);
    sc.name = "sim1_free";
    sc.description = "Simulation 1 input, no external load";
    sc.tau_ext = nullptr;
    return sc;
  }
  std::ostringstream known;
  for (const auto& s : ListScenarios()) known << " " << s.name;
  throw InputError("", 0, "--scenario", "unknown scenario '" + name + "'; known:" + known.str());
}

}  // namespace softdob
