#ifndef SOFTDOB_TESTS_IDENTIFICATION_MODEL_TWO_LOGS_H_
#define SOFTDOB_TESTS_IDENTIFICATION_MODEL_TWO_LOGS_H_
// Synthetic identification logs the identification tests share: the paper's simulated
// robot with distinct stiffness and damping per coordinate, logs of model (2) itself
// (RK4 at 1/64 of the sample period), and posture noise (white or low-pass filtered).
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "identification/ident_log.h"
#include "problems/dynamics.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"

namespace softdob::test {

// The paper's simulated robot, `mass` per segment, K = diag(3, 4, 5, 3.5, 4.5, 2.5) N/m,
// D = diag(0.24, 0.3, 0.36, 0.27, 0.33, 0.39) N s/m.
inline Model TruthModel(double mass) {
  Model m = MakePaperSimulationModel();
  for (auto& s : m.segments) s.mass = mass;
  Eigen::VectorXd k(6), d(6);
  k << 3.0, 4.0, 5.0, 3.5, 4.5, 2.5;
  d << 0.24, 0.3, 0.36, 0.27, 0.33, 0.39;
  m.stiffness = k.asDiagonal();
  m.damping = d.asDiagonal();
  return m;
}

// The first segment of TruthModel alone (2 coordinates, paired torques): the same physics
// at a ninth of the cost per sample, for the tests that repeat fits.
inline Model OneSegmentModel(double mass) {
  Model m = TruthModel(mass);
  m.segments.resize(1);
  m.stiffness = Eigen::MatrixXd(m.stiffness.topLeftCorner(2, 2));
  m.damping = Eigen::MatrixXd(m.damping.topLeftCorner(2, 2));
  ChooseQuadrature(&m);
  return m;
}

// `n` paired-torque levels [N m] for `nu` inputs, alternating in sign from one level to the
// next, each of a seeded random size in [0.7, 1] x amplitude: every step moves every
// coordinate by a similar amount, so each window informs each damping alike.
inline std::vector<Eigen::VectorXd> AlternatingSteps(int n, int nu, double amplitude,
                                                      uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> a(0.7 * amplitude, amplitude);
  std::vector<Eigen::VectorXd> u(n, Eigen::VectorXd::Zero(nu));
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < nu; ++j) u[k][j] = (k % 2 == 0 ? 1 : -1) * (j % 2 == 0 ? 1 : -1) * a(rng);
  }
  return u;
}

// Six paired-torque steps [N m] (rows of a fixed table, times `scale`).
inline std::vector<Eigen::VectorXd> StepInputs(double scale = 0.3) {
  const double a[6][6] = {{0.05, -0.05, 0.03, 0.02, -0.04, 0.05},
                          {-0.03, 0.04, 0.05, -0.05, 0.02, 0.03},
                          {0.02, 0.05, -0.04, 0.03, 0.05, -0.02},
                          {0.04, -0.02, 0.02, 0.05, -0.03, -0.05},
                          {-0.05, -0.03, -0.02, -0.04, 0.04, 0.02},
                          {0.01, 0.02, 0.04, -0.02, -0.05, 0.04}};
  std::vector<Eigen::VectorXd> u;
  for (const auto& row : a) u.push_back(scale * Eigen::Map<const Eigen::VectorXd>(row, 6));
  return u;
}

// Model (2) itself, D qd = A(q) u - K q - f_stiff(q) - G(q), integrated by RK4 at 1/substeps
// of the 10 ms sample period (64: global error ~ (h K / D)^4 ~ 1e-11 relative), from q = 0, each
// input of `inputs` held `hold` seconds (steps on sample times): the noise-free log that
// an exact damping recovery needs (CVODE on model (1) with tiny masses is off model (2) by
// m K / D^2 ~ 1e-5).
inline SimulationLog IntegrateModelTwo(const Model& model, const std::vector<Eigen::VectorXd>& inputs,
                                       double hold, int substeps = 64) {
  const int per = static_cast<int>(std::lround(hold / 0.01));
  const int nq = model.nq(), n = per * static_cast<int>(inputs.size());
  const Eigen::VectorXd inv_d = model.damping.diagonal().cwiseInverse();
  auto rate = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& u) {
    Eigen::VectorXd f, g;
    Eigen::MatrixXd am;
    CalcElasticForces<double, double>(model, q, &f);
    CalcGravityForces<double, double>(model, q, &g);
    CalcActuationMatrix<double, double>(model, q, &am);
    return Eigen::VectorXd((am * u - f - g).cwiseProduct(inv_d));
  };
  SimulationLog log;
  log.t.resize(n);
  log.q_true.resize(n, nq);
  log.u.resize(n, model.nu());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  const int kSub = substeps;
  const double h = 0.01 / kSub;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd& u = inputs[k / per];
    log.t[k] = 0.01 * k;
    log.q_true.row(k) = q.transpose();
    log.u.row(k) = u.transpose();
    for (int s = 0; s < kSub; ++s) {
      const Eigen::VectorXd k1 = rate(q, u);
      const Eigen::VectorXd k2 = rate(q + 0.5 * h * k1, u);
      const Eigen::VectorXd k3 = rate(q + 0.5 * h * k2, u);
      const Eigen::VectorXd k4 = rate(q + h * k3, u);
      q += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  log.q = log.q_true;
  return log;
}

// The identification log of a simulation: q_true plus seeded Gaussian noise of standard
// deviation `noise` [m] per sample, white (pole = 0) or first-order low-pass filtered,
// n_k = pole n_{k-1} + sqrt(1 - pole^2) e_k (stationary, same standard deviation; lag-j
// correlation pole^j, i.e. a correlation time of -h / ln(pole)).
inline IdentLog ToIdentLog(const SimulationLog& s, double noise, uint64_t seed, double pole = 0) {
  IdentLog log;
  log.name = "sim";
  log.t = s.t;
  log.q = s.q_true;
  log.u = s.u;
  if (noise > 0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> e(0.0, noise);
    Eigen::VectorXd n = Eigen::VectorXd::Zero(log.q.cols());
    const double gain = std::sqrt(1 - pole * pole);
    for (int i = 0; i < log.q.rows(); ++i) {
      for (int j = 0; j < log.q.cols(); ++j) {
        n[j] = i == 0 ? e(rng) : pole * n[j] + gain * e(rng);
        log.q(i, j) += n[j];
      }
    }
  }
  return log;
}

}  // namespace softdob::test

#endif  // SOFTDOB_TESTS_IDENTIFICATION_MODEL_TWO_LOGS_H_
