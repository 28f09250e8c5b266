#ifndef SOFTDOB_ESTIMATION_LOCALISATION_H_
#define SOFTDOB_ESTIMATION_LOCALISATION_H_

// Contact localisation along the body (issue 8): the body point (segment i, fraction s)
// and the force f (S_0) that best explain a configuration-space estimate tau (nq),
//     min_{i, s in [0, 1], f}  || L^-1 (Jc(q; i, s)^T f - tau) ||^2,
// Jc the translational Jacobian of the point (problems/kinematics.h, CalcBodyPoint's Jv),
// L the Cholesky factor of tau's covariance Sigma = L L^T (estimate_covariance.h), so the
// cost is a chi-square-distributed residual when the model is right (identity: plain
// least squares). Jc's columns of segments beyond i are zero: a force on segment i
// moves only the coordinates of segments up to i, which is what identifies the segment.
// For each segment and each start fraction (options.starts) Ceres (Levenberg-Marquardt,
// s bounded to [0, 1], autodiff through the kinematics templated on the scalar) refines
// (s, f) from f's weighted least-squares value at the start fraction.
//
// The result is the candidate of least cost, except that a more proximal segment is
// preferred when the distal one's extra freedom (it can also explain the coordinates of
// the segments in between, whose tau is noise when the force is proximal) does not improve
// the cost significantly (a likelihood-ratio test, proximal_level). It is AMBIGUOUS when another candidate more
// than min_separation away along the body (arc coordinate i + s, in segment lengths)
// explains tau within ambiguity_chi2 of the best cost. Two cases where that is the
// physics, not the solver: the point (i, 1) is the point (i + 1, 0) (kept apart by
// min_separation); and on segment 1 of a robot with 3 coordinates per segment (dx, dy,
// dL) a force has 3 unknowns plus s against 3 equations, so every s explains tau exactly.
//
// Throws nothing; CHECKs sizes and that Sigma is positive definite.

#include <Eigen/Core>
#include <vector>

#include "problems/robot_model.h"

namespace softdob {

struct LocalisationOptions {
  std::vector<double> starts = {0.2, 0.5, 0.8};  // start fractions per segment, in [0, 1]
  double ambiguity_chi2 = 1.0;   // cost difference below which another point is as good
  double min_separation = 0.25;  // [segment lengths] along the body for "another point"
  int max_iterations = 100;
  // Nested-model preference (0: off): the most proximal segment whose best cost exceeds
  // the overall best by less than the (1 - proximal_level) chi-square quantile with the
  // extra coordinates as degrees of freedom is chosen (likelihood-ratio test).
  double proximal_level = 0.05;
  bool IsValid(std::string* error) const;
};

struct ContactCandidate {
  int segment = 0;          // 0-based
  double s = 0.5;           // fraction along the segment
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N], S_0
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // [m], S_0
  double chi2 = 0.0;        // ||L^-1 (Jc^T f - tau)||^2 (dimensionless)
  double residual_norm = 0.0;  // ||Jc^T f - tau|| [N]
  double arc() const { return segment + s; }  // [segment lengths] from the base
};

struct Localisation {
  ContactCandidate best;
  bool ambiguous = false;
  // The best candidate that is at least min_separation away from `best` (chi2 = +inf and
  // segment -1 if none).
  ContactCandidate runner_up;
  std::vector<ContactCandidate> candidates;  // every converged start, by increasing chi2
  int solver_failures = 0;
};

class ContactLocaliser {
 public:
  // CHECKs the model (ValidateModel) and that the options are valid.
  explicit ContactLocaliser(const Model& model, const LocalisationOptions& options = {});
  // q (nq) [m], tau (nq) [N], cov (nq x nq, SPD) [N^2]. Pass an identity cov for plain
  // least squares.
  Localisation Localise(const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                        const Eigen::MatrixXd& cov) const;
  const LocalisationOptions& options() const { return options_; }

 private:
  Model model_;
  LocalisationOptions options_;
};

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_LOCALISATION_H_
