#ifndef SOFTDOB_ESTIMATION_SENSITIVITY_H_
#define SOFTDOB_ESTIMATION_SENSITIVITY_H_

// The smallest force each body point can feel (docs/detection.md): for a posture q, the
// force normal to the backbone at (segment, s) that the change test (change_test.h) detects
// with probability `probability` within `within` seconds at its onset threshold, from the
// covariance the test uses.
//
// A force f along a unit normal d at the point adds tau = Jc^T d f to the load. The onset
// window of n samples (the longest of the test's windows no longer than `within`) against a
// full reference window has covariance C (OnsetWindowCovariance), and under the load its
// statistic z = d_w^T C^-1 d_w is non-central chi-square with nq degrees of freedom and
// non-centrality lambda = f^2 d^T Jc C^-1 Jc^T d. The window alone already reaches the
// probability when lambda >= lambda*, P(chi2'(nq, lambda*) > threshold) = probability (the
// GLR's maximum over windows can only do better), so
//     f_min(d) = sqrt(lambda* / (d^T M d)),   M = N^T Jc C^-1 Jc^T N  (2 x 2),
// N the two normals: the best direction's is sqrt(lambda* / mu_max), the worst's
// sqrt(lambda* / mu_min), mu the eigenvalues of M.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimation/contact_detector.h"
#include "problems/robot_model.h"

namespace softdob {

// P(X > x) for X non-central chi-square(dof, lambda): the Poisson(lambda / 2) mixture of
// central chi-square(dof + 2 j) survivals (terms to 1e-14 of the total). CHECKs dof >= 1,
// lambda >= 0.
double NoncentralChiSquareSurvival(double x, int dof, double lambda);
// lambda* with NoncentralChiSquareSurvival(threshold, dof, lambda*) = power (in (0, 1),
// CHECKed), by bisection to 1e-10 relative.
double NoncentralityForPower(double threshold, int dof, double power);

// The onset window's covariance at rest for the longest window no longer than `within` [s]
// (CHECKed >= options.min_window), at sample period h [s] and gain gamma: Theorem 3's noise
// (noise_cov = gamma W / 2), options.white_noise and options.load_model's constant, with the
// full reference window (change_test.h's C_n).
Eigen::MatrixXd OnsetWindowCovariance(const DetectorOptions& options, const Eigen::MatrixXd& noise_cov,
                                      double gamma, double h, double within);

struct SensitivityPoint {
  int segment = 0;     // 0-based
  double s = 0.0;      // fraction along the segment
  double f_best = 0.0;   // [N] the most sensitive normal direction
  double f_worst = 0.0;  // [N] the least sensitive (infinite where the point cannot be felt)
};

// The map at `cells` points per segment (s = (k + 1/2) / cells) for posture q, window
// covariance C (nq x nq) and onset threshold; probability in (0, 1). CHECKs sizes.
std::vector<SensitivityPoint> CalcSensitivity(const Model& model, const Eigen::VectorXd& q,
                                              const Eigen::MatrixXd& window_cov, double threshold,
                                              double probability, int cells);

class Estimator;

// The map along a log through an estimator that ran on it (its change test's rest
// threshold and calibrated covariance): at the first row and then every `interval` s, the
// map at the row's q and gain. Rows: t [s], segment (1-based), s, f_best [N], f_worst [N].
// Throws InputError when the estimator has no change test (--detector=change and a
// covariance). t, q: the log's rows; gamma: the gain per row (estimate.csv's).
std::vector<std::string> SensitivityColumns();
Eigen::MatrixXd SensitivityTable(const Estimator& est, const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
                                 const Eigen::VectorXd& gamma, double interval, double within,
                                 double probability, int cells);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_SENSITIVITY_H_
