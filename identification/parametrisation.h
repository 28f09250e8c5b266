#ifndef SOFTDOB_IDENTIFICATION_PARAMETRISATION_H_
#define SOFTDOB_IDENTIFICATION_PARAMETRISATION_H_
// Which model parameters are identified, and how they map into the model.
//
// Every identified parameter is positive and log-parametrised: theta = ln(value) for
// stiffness and damping, theta = ln(scale) for the actuation (scale multiplies the initial
// model's slope or chamber gain). Only the diagonals of K and D are identified; the
// off-diagonal entries of K stay as in the initial model, D is diagonal.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "problems/robot_model.h"

namespace softdob {

enum class StiffnessParametrisation {
  kPerCoordinate,  // one k per coordinate (K_ii)
  kPerSegment,     // one k per segment for (dx, dy), and one for dL when present
};
enum class ActuationParametrisation {
  kFixed,        // the initial model's actuation is kept
  kGlobalSlope,  // kChambers: one scale on chamber_moment_slope
  kPerChamber,   // kChambers: one scale per chamber (on chamber_gain)
};
// "per_coordinate", "per_segment" / "fixed", "global", "per_chamber"; false when unknown.
bool ParseStiffnessParametrisation(const std::string& s, StiffnessParametrisation* out);
bool ParseActuationParametrisation(const std::string& s, ActuationParametrisation* out);
const char* StiffnessParametrisationName(StiffnessParametrisation p);
const char* ActuationParametrisationName(ActuationParametrisation p);

struct ParameterMap {
  // Stiffness: K_ii = exp(theta_k[k_index[i]]), i = 0..nq-1.
  std::vector<int> k_index;
  std::vector<std::string> k_names;  // num_k()
  // Actuation: column j of A is scaled by exp(theta_a[a_index[j]]), or fixed when -1.
  std::vector<int> a_index;           // nu
  std::vector<std::string> a_names;   // num_a()
  // Damping (transients): D_ii = exp(theta_d[i]).
  std::vector<std::string> d_names;   // nq
  int num_k() const { return static_cast<int>(k_names.size()); }
  int num_a() const { return static_cast<int>(a_names.size()); }
};

// Builds the map for `model`. Actuation on a kPairedTorques model has no parameter in the
// model file: anything but kFixed gives kFixed and a message in *note (may be null).
ParameterMap MakeParameterMap(const Model& model, StiffnessParametrisation stiffness,
                              ActuationParametrisation actuation, std::string* note);

// Initial theta from the model (theta_k = ln K_ii, averaged over shared coordinates in log;
// theta_a = 0). CHECKs that the diagonals are positive.
Eigen::VectorXd InitialLogStiffness(const Model& model, const ParameterMap& map);

// Writes theta_k, theta_a into a copy of `initial` (K diagonal; slope for kGlobalSlope;
// chamber_gain, filled with 1 when empty, for kPerChamber).
Model ApplyStatics(const Model& initial, const ParameterMap& map, const Eigen::VectorXd& theta_k,
                   const Eigen::VectorXd& theta_a);
// D = diag(exp(theta_d)).
Model ApplyDamping(const Model& model, const Eigen::VectorXd& theta_d);

}  // namespace softdob

#endif  // SOFTDOB_IDENTIFICATION_PARAMETRISATION_H_
