// The robust loss of the statics stage (IdentificationOptions::loss, softdob_identify
// --loss): on a log where some holds are outliers (the arm leaned on something that is not
// logged), Huber and Cauchy recover the stiffness much closer to the truth than the squared
// loss, and a scale far above the outliers' residuals gives the squared loss's fit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "identification/identify.h"
#include "problems/scenarios.h"
#include "problems/statics.h"

namespace softdob {
namespace {

constexpr int kHolds = 12;            // 2 s each at 100 Hz
constexpr int kPerHold = 200;
constexpr double kNoise = 1e-4;       // [m] posture noise per sample
constexpr double kContactLoad = 0.03;  // [N] unlogged load in the outlier holds (~1.1 cm)

// The paper's simulated robot (0.1 kg segments: gravity matters) with distinct stiffness.
Model Truth() {
  Model m = MakePaperSimulationModel();
  for (auto& s : m.segments) s.mass = 0.1;
  Eigen::VectorXd k(6);
  k << 3.0, 4.0, 5.0, 3.5, 4.5, 2.5;
  m.stiffness = k.asDiagonal();
  return m;
}

// kHolds exact static equilibria held kPerHold samples each, seeded noise on q; in the
// holds `outliers` an unlogged constant load of kContactLoad per coordinate (signs
// alternating) displaces the arm: those rest phases do not satisfy K q + G = A u.
IdentLog MakeLog(const Model& truth, const std::vector<int>& outliers) {
  const int n = kHolds * kPerHold;
  IdentLog log;
  log.name = "holds_with_outliers";
  log.t.resize(n);
  log.q.resize(n, truth.nq());
  log.u.resize(n, truth.nu());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u_draw(-0.05, 0.05);
  std::normal_distribution<double> noise(0.0, kNoise);
  Eigen::VectorXd q_prev = Eigen::VectorXd::Zero(truth.nq());
  for (int h = 0; h < kHolds; ++h) {
    Eigen::VectorXd u(truth.nu());
    for (int j = 0; j < u.size(); ++j) u[j] = u_draw(rng);
    Eigen::VectorXd load = Eigen::VectorXd::Zero(truth.nq());
    if (std::find(outliers.begin(), outliers.end(), h) != outliers.end()) {
      for (int i = 0; i < load.size(); ++i) load[i] = (i % 2 == 0 ? 1.0 : -1.0) * kContactLoad;
    }
    const StaticSolution sol = SolveStaticEquilibrium(truth, u, load, q_prev);
    EXPECT_TRUE(sol.converged) << sol.message;
    q_prev = sol.q;
    for (int k = 0; k < kPerHold; ++k) {
      const int row = h * kPerHold + k;
      log.t[row] = 0.01 * row;
      log.u.row(row) = u.transpose();
      for (int i = 0; i < truth.nq(); ++i) log.q(row, i) = sol.q[i] + noise(rng);
    }
  }
  return log;
}

// Largest relative stiffness error of the statics fit with `loss` at `scale`.
double WorstStiffnessError(const Model& truth, const IdentLog& log, const std::string& loss,
                           double scale) {
  Model initial = truth;
  initial.stiffness = 3.0 * Eigen::MatrixXd::Identity(6, 6);
  IdentificationOptions o;
  o.transients = false;
  o.rest.q_threshold = 1e-3;
  o.loss = loss;
  o.loss_scale = scale;
  const IdentificationResult r = IdentifyStatics(initial, {log}, o);
  EXPECT_EQ(r.rest_phases.size(), static_cast<size_t>(kHolds)) << loss;
  double worst = 0;
  for (int i = 0; i < 6; ++i) {
    const double k = r.model.stiffness(i, i), k_true = truth.stiffness(i, i);
    worst = std::max(worst, std::abs(k - k_true) / k_true);
  }
  return worst;
}

TEST(RobustLoss, RecoversStiffnessDespiteOutlierHolds) {
  const Model truth = Truth();
  const double clean = WorstStiffnessError(truth, MakeLog(truth, {}), "none", 1e-2);
  const IdentLog log = MakeLog(truth, {3, 8});
  const double squared = WorstStiffnessError(truth, log, "none", 1e-2);
  // The default scale 1e-2 [m] lies between the norms of the good phases' whitened
  // residuals w |J_q^-1 f| (w = sqrt(200) times the phase mean's noise 1e-4 / sqrt(200) in
  // each of 6 coordinates: ~2.5e-4) and the outliers' (w times their ~1.1 cm displacement:
  // 0.15 and 0.17).
  const double huber = WorstStiffnessError(truth, log, "huber", 1e-2);
  const double cauchy = WorstStiffnessError(truth, log, "cauchy", 1e-2);
  // A scale far above every residual: the loss is quadratic throughout.
  const double huber_wide = WorstStiffnessError(truth, log, "huber", 1e3);
  std::cout << "worst relative stiffness error: clean log " << clean << "; with 2 outlier holds: "
            << "squared " << squared << ", huber " << huber << ", cauchy " << cauchy
            << ", huber at scale 1e3 " << huber_wide << "\n";
  EXPECT_GT(squared, 0.1);  // the outliers matter
  EXPECT_LT(huber, 0.2 * squared);
  EXPECT_LT(cauchy, 0.2 * squared);
  EXPECT_NEAR(huber_wide, squared, 1e-6 * squared);
}

}  // namespace
}  // namespace softdob
