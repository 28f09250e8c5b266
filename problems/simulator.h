#ifndef SOFTDOB_PROBLEMS_SIMULATOR_H_
#define SOFTDOB_PROBLEMS_SIMULATOR_H_

// Simulator of the full dynamics (1) with inputs and external loads given as functions of
// time, sampled at a fixed rate like motion capture.
//
// Integrators (chosen by measurement, docs/model.md, Integrators): fixed-step classical RK4, the
// embedded Dormand-Prince 5(4) pair with PI step-size control (Hairer, Norsett, Wanner,
// "Solving ODEs I", II.4), and SUNDIALS CVODE's variable-order BDF (the default). The problem
// is stiff (fastest mode ~ 4e3 1/s at d = 0.1 m): the explicit methods are stability-limited
// near dt ~ 5e-4 s. Measured on the paper's Simulation 1 (30 s, rel_tol 1e-8):
// DOPRI5 33777 steps, 1.88 s; CVODE 6888 steps, 0.18 s; the two agree to 1e-9 m in q.
// Each output sample is hit exactly (a stop time / shortened step), so steps in u or loads
// placed on sample times are resolved exactly.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "problems/contact.h"
#include "problems/robot_model.h"

namespace softdob {

enum class Integrator {
  kRk4,              // classical fixed-step RK4 (rk4_step)
  kDormandPrince45,  // explicit embedded 5(4) with PI step control
  kCvodeBdf,         // SUNDIALS CVODE, variable-order BDF, dense Newton (stiff)
};
const char* IntegratorName(Integrator i);
// "rk4", "dopri5", "cvode"; false when unknown.
bool ParseIntegrator(const std::string& name, Integrator* out);

struct SimulationOptions {
  Integrator integrator = Integrator::kCvodeBdf;
  double duration = 30.0;        // [s]
  double sample_period = 0.01;   // [s], 100 Hz like motion capture
  double rk4_step = 2.5e-4;      // [s]
  double rel_tol = 1e-8;         // DOPRI5 error control
  double abs_tol = 1e-10;        // [m], [m/s]
  double max_step = 5e-3;        // [s]
  double q_noise_std = 0.0;      // [m], white noise added to the logged q only
  uint64_t seed = 1;             // for the measurement noise
  // Returns "" when valid, else which field is wrong and why.
  std::string Validate() const;
};

// Everything that defines a run.
struct Scenario {
  std::string name;
  std::string description;
  Model model;
  Eigen::VectorXd q0;   // nq; empty = 0
  Eigen::VectorXd qd0;  // nq; empty = 0
  std::function<Eigen::VectorXd(double t)> input;    // u(t), nu; empty = 0
  std::function<Eigen::VectorXd(double t)> tau_ext;  // configuration-space load, nq; may be empty
  std::vector<PointLoad> point_loads;
  std::vector<PenaltyContact> contacts;
  // Times [s] where u or a load jumps: the integrator stops and restarts there.
  std::vector<double> breakpoints;
  SimulationOptions options;
};

// Sampled output. Row k is time t[k] = k * sample_period.
struct SimulationLog {
  Eigen::VectorXd t;          // samples
  Eigen::MatrixXd q;          // samples x nq, with measurement noise when requested
  Eigen::MatrixXd q_true;     // samples x nq, noise-free
  Eigen::MatrixXd qd;         // samples x nq, true velocity (never given to observers)
  Eigen::MatrixXd u;          // samples x nu
  Eigen::MatrixXd tau_ext;    // samples x nq, ground-truth sum of all external loads
  Eigen::MatrixXd f_ext;      // samples x 3, total Cartesian external force [N], S_0
  Eigen::MatrixXd p_ext;      // samples x 3, force-weighted application point (0 if none)
  Eigen::VectorXd energy;     // samples, kinetic + potential [J]
  Eigen::VectorXd dissipated; // samples, int_0^t qd^T D qd dt [J]
  Eigen::VectorXd ext_work;   // samples, int_0^t qd^T (A u + tau_ext) dt [J]
  bool ok = true;
  std::string error;          // why the run stopped early (diverged, step too small)
  int64_t steps = 0;
  int64_t rejected_steps = 0;
  double wall_seconds = 0;
};

SimulationLog Simulate(const Scenario& scenario);

// Column names of the CSV time series: t, q0.., u0.., tau_ext0.., f_ext0..2, p_ext0..2,
// q_true0.., qd_true0.. (ground truth columns are optional for readers).
std::vector<std::string> LogColumns(int nq, int nu);
Eigen::MatrixXd LogTable(const SimulationLog& log);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_SIMULATOR_H_
