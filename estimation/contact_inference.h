#ifndef SOFTDOB_ESTIMATION_CONTACT_INFERENCE_H_
#define SOFTDOB_ESTIMATION_CONTACT_INFERENCE_H_

// Where on the body a contact is, as inference (docs/contact.md): the posterior over the
// body point (segment i, fraction s) of one contact that explains a contact load tau (nq,
// the settled load against its pre-contact baseline, contact_load.h) with covariance C,
// and the force there.
//
// Force model. At the point, with n1, n2 the local frame's x and y axes (normal to the
// backbone) and t its z axis (the backbone's tangent), f = x1 n1 + x2 n2 + x3 t:
//  - friction = 0: f normal to the backbone (x3 = 0), what a frictionless push, a pole or a
//    table gives;
//  - friction mu > 0 (default 0.3): x3 has a Gaussian prior of standard deviation
//    mu |(x1, x2)| (the normal-only fit's normal force), a soft Coulomb bound;
//  - free_force: a free 3-D force (no prior; the tangential component is poorly observed,
//    the coordinates barely change under a load along the backbone).
// At each point the force is the weighted least-squares one (linear: tau = Jc^T f), so
//     J(i, s) = chi2(i, s) / c + x3^2 / (mu |x12|)^2,   chi2 = ||L^-1 (Jc^T f - tau)||^2,
// C = L L^T, and c = 1 + kappa^2 tau^T C^-1 tau / nq the model-error inflation: a model
// error proportional to the load (kappa, CalibrateContactModelError: the PCC model's leak of
// a proximal load into distal coordinates, the posture's error) shaped like C.
//
// Posterior: uniform prior in arc length (segment lengths) over the body, profile likelihood
// exp(-J / 2) on `cells` cells per segment (cell centres); the best cell is refined by a
// golden-section search of s over it and its neighbours (the force solved at every s, so no
// result sits where a start put it). The credible set at `level` is the highest-posterior
// cells whose mass reaches level, reported as arc intervals (merged neighbours). It is
// AMBIGUOUS (flags below) when the set touches more than one segment, is wider than
// max_width segment lengths, or the forces across it differ by more than max_force_spread
// (f_hi / f_lo): the data do not determine the point or the force. The maximum of such a
// posterior is arbitrary (on the first segment of an arm with 2 coordinates per segment
// every s fits, and the force grows without bound toward the base), so an ambiguous
// contact reports the posterior's MEDIAN along the body (the arc point splitting its mass
// in half) and the force there, beside the interval and the force range; an unambiguous
// one its refined maximum.
//
// Cost: cells x num_segments kinematics of a body point and 3 x 3 solves, plus ~30 for the
// refinement: 0.17-0.2 ms for 3 segments on this machine, 4-9x faster than
// ContactLocaliser::Localise on the same input (benchmarks/estimation/localisation_benchmark.cc).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimation/localisation.h"  // ContactCandidate, KnownContact
#include "problems/robot_model.h"

namespace softdob {

struct ContactInferenceOptions {
  int cells = 40;                 // per segment, >= 4
  double level = 0.9;             // credible level in (0, 1)
  double friction = 0.3;          // >= 0, finite: tangential prior sd / normal force
  bool free_force = false;        // a free 3-D force instead (friction ignored)
  double model_error = 0.0;       // kappa >= 0 (CalibrateContactModelError)
  double max_width = 0.25;        // [segment lengths] > 0
  double max_force_spread = 1.5;  // >= 1
  bool IsValid(std::string* error) const;
};

// Why a contact is ambiguous (bit flags).
enum AmbiguityFlag : int {
  kAmbiguityNone = 0,
  kAmbiguityMultiSegment = 1,  // the credible set touches more than one segment
  kAmbiguityWide = 2,          // wider than max_width
  kAmbiguityForceSpread = 4,   // f_hi / f_lo > max_force_spread over the set
};

struct PosteriorCell {
  int segment = 0;      // 0-based
  double s = 0.5;       // cell centre
  double chi2 = 0.0;    // of the force at the centre (untempered)
  double cost = 0.0;    // J
  double posterior = 0.0;  // mass of the cell (sums to 1)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N], S_0
  bool in_set = false;  // in the credible set
};

struct ArcInterval {
  double lo = 0.0, hi = 0.0;  // [segment lengths] from the base (arc = segment + s)
  double mass = 0.0;
};

struct ContactInference {
  // The refined maximum, or the posterior median when ambiguous (chi2 untempered).
  ContactCandidate best;
  bool median_point = false;  // best is the posterior median (ambiguous)
  std::vector<PosteriorCell> cells;  // segment-major, s increasing
  std::vector<ArcInterval> credible;  // increasing arc
  double level = 0.9;
  double set_width = 0.0;   // [segment lengths] total length of the credible set
  int set_segments = 0;     // segments the set touches
  int set_segment = -1;     // 0-based, when the set lies in one segment; -1 otherwise
  double force_lo = 0.0, force_hi = 0.0;  // [N] |f| range over the set's cells
  double inflation = 1.0;   // c
  int dof = 0;              // nq - force parameters - 1 (s)
  double p_value = 1.0;     // P(chi-square(dof) >= best.chi2 / c); 1 when dof <= 0
  int flags = kAmbiguityNone;
  bool ambiguous() const { return flags != kAmbiguityNone; }
  // Whether arc (segment lengths from the base) lies in the credible set.
  bool InSet(double arc) const;
};

// q (nq) [m], tau (nq) [N], cov (nq x nq, SPD) [N^2]. CHECKs sizes, PD and options.IsValid;
// a zero tau gives a flat posterior (flagged). model must pass ValidateModel (CHECKed).
ContactInference InferContact(const Model& model, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& tau, const Eigen::MatrixXd& cov,
                              const ContactInferenceOptions& options);

// An inference as a Localisation (localisation.h): best = inference.best, ambiguous =
// inference.ambiguous(), the candidates each segment's best cell by increasing chi2, the
// runner-up the best candidate more than min_separation away along the body (segment -1,
// chi2 +inf if none).
Localisation AsLocalisation(const ContactInference& inference, double min_separation);

// The force model's fit at a KNOWN point: min over the force of J (untempered), its chi2,
// the force [N] and d2 = tau^T cov^-1 tau.
struct PointFit {
  double chi2 = 0.0, cost = 0.0, d2 = 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
};
PointFit FitAtPoint(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                    const Eigen::MatrixXd& cov, int segment, double s,
                    const ContactInferenceOptions& options);

struct ContactModelErrorCalibration {
  int contacts = 0;
  int dof = 0;               // nq - force parameters (the point is known)
  double mean_chi2 = 0.0;    // untempered, at the known points
  double kappa = 0.0;        // ContactInferenceOptions::model_error
  double mean_inflated = 0.0;  // mean chi2 / c at kappa (dof when kappa > 0)
};
// kappa such that the mean over the known contacts of chi2 / (1 + kappa^2 d2 / nq) equals
// dof (bisection; 0 when the mean chi2 is already <= dof): a model error proportional to the
// load, calibrated on contacts at known points (a calibration or tuning set, never the data
// then evaluated). No contacts: kappa 0. CHECKs sizes and PD.
ContactModelErrorCalibration CalibrateContactModelError(const Model& model,
                                                        const std::vector<KnownContact>& contacts,
                                                        const ContactInferenceOptions& options);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_CONTACT_INFERENCE_H_
