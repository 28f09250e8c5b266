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
// the cost significantly (a likelihood-ratio test, proximal_level; with its threshold scaled
// by junction_chi2_scale when the distal point is within min_separation of the junction).
// It is AMBIGUOUS when another candidate more
// than min_separation away along the body (arc coordinate i + s, in segment lengths)
// explains tau within ambiguity_chi2 of the best cost. Two cases where that is the
// physics, not the solver: the point (i, 1) is the point (i + 1, 0) (kept apart by
// min_separation); and on segment 1 of a robot with 3 coordinates per segment (dx, dy,
// dL) a force has 3 unknowns plus s against 3 equations, so every s explains tau exactly.
//
// Throws nothing; CHECKs sizes and that Sigma is positive definite.

#include <Eigen/Core>
#include <limits>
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
  // >= 1: the scale of that test's threshold when the distal candidate lies within
  // min_separation of its segment's base, i.e. of the proximal segment's tip. Near a
  // junction the two hypotheses differ only by the distal point's short lever on the
  // distal segment's coordinates, the same order as the model error's leak into them (the
  // twin's non-PCC deformation moves a few per cent of a proximal load there), so the
  // chi-square of a noise-only covariance overstates the evidence by the factor by which
  // the residual at a KNOWN point exceeds its expectation: CalibrateContactChi2Scale.
  // 1: the plain test everywhere.
  double junction_chi2_scale = 1.0;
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

// A contact part with a known contact point (a calibration push): q, tau (nq), cov (nq x nq,
// SPD) as passed to Localise, the 0-based segment and fraction s of the point.
struct KnownContact {
  Eigen::VectorXd q, tau;
  Eigen::MatrixXd cov;
  int segment = 0;
  double s = 0.5;
};
struct ContactChi2Calibration {
  int contacts = 0;
  int dof = 0;            // nq - 3: the force is fitted at the known point
  double mean_chi2 = 0;   // mean of min_f ||L^-1 (Jc(q; i, s)^T f - tau)||^2 at the known points
  double scale = 1.0;     // max(1, mean_chi2 / dof): LocalisationOptions::junction_chi2_scale
};
// On contacts at KNOWN points (a calibration set, never the data then evaluated): the
// weighted least-squares force at each point and its chi2, chi-square(nq - 3) if cov were
// the whole error; the ratio of the mean to nq - 3 is the overdispersion the model error
// adds. CHECKs sizes and PD; no contacts: scale 1.
ContactChi2Calibration CalibrateContactChi2Scale(const Model& model,
                                                 const std::vector<KnownContact>& contacts);

// A localisation's solution scored under another covariance (issue 22): the segment, point
// and force stay those Localise chose (with its own covariance, e.g. the noise alone), and
// their residuals are weighed with `cov` (e.g. the predicted covariance, whose model-error
// and motion terms the noise leaves out), so the statistic is on the chi-square scale its
// threshold assumes. With cov the covariance Localise was given, chi2 equals best.chi2 and
// ambiguous equals Localisation::ambiguous (for a contact inference's AsLocalisation,
// contact_inference.h: chi2 equals it to rounding, and `ambiguous` stays this runner-up
// test while Localisation::ambiguous is the inference's flags). With another cov, r is not cov's least-squares
// residual, so chi2 is at least that fit's and its mean exceeds dof by the weighting
// mismatch (tr(B cov) - dof, B = (I - P)^T cov^-1 (I - P), P the localiser's weighted
// projection onto the fitted directions): 1.06 on dof 5 in
// LocalisationScore.PredictedChi2HasTheChiSquareMeanWhereTheNoiseOnesDoesNot. The p-value
// is chi-square(dof)'s all the same: approximate, and no larger than cov's own fit would
// give.
struct LocalisationScore {
  double chi2 = 0.0;     // r^T cov^-1 r, r = Jc(q; best)^T f_best - tau (dimensionless)
  // nq - rank of d(Jc^T f)/d(s, f) at the best point: nq - 4 in general; on a first segment
  // with k < 4 coordinates (every s fits them) nq - k; more when f ~ 0 (no s direction).
  int dof = 0;
  double p_value = 1.0;  // P(chi-square(dof) >= chi2); 1 when dof = 0
  // The candidate at least min_separation away from `best` of least re-scored chi2
  // (segment -1, chi2 +inf if none), and whether it is within ambiguity_chi2 of the best's.
  int runner_up_segment = -1;
  double runner_up_s = 0.0;
  double runner_up_chi2 = std::numeric_limits<double>::infinity();
  bool ambiguous = false;
};

class ContactLocaliser {
 public:
  // Throws InputError when the model fails ValidateModel or the options are invalid.
  explicit ContactLocaliser(const Model& model, const LocalisationOptions& options = {});
  // q (nq) [m], tau (nq) [N], cov (nq x nq, SPD) [N^2]. Pass an identity cov for plain
  // least squares.
  Localisation Localise(const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                        const Eigen::MatrixXd& cov) const;
  // `localisation` (Localise's result on these q, tau) scored under cov (nq x nq, SPD)
  // [N^2]: LocalisationScore. CHECKs sizes and PD; a localisation without a best candidate
  // (segment -1) gives chi2 +inf, dof 0, p_value 0.
  LocalisationScore Score(const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                          const Localisation& localisation, const Eigen::MatrixXd& cov) const;
  const LocalisationOptions& options() const { return options_; }

 private:
  Model model_;
  LocalisationOptions options_;
};

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_LOCALISATION_H_
