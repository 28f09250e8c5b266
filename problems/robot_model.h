#ifndef SOFTDOB_PROBLEMS_ROBOT_MODEL_H_
#define SOFTDOB_PROBLEMS_ROBOT_MODEL_H_

// Parameters of a serial PCC soft robot (docs/model.md), templated on the scalar type
// (pinocchio's ModelTpl<Scalar> pattern) so that identification can make any parameter a
// ceres::Jet. Physics only: no measurements, no observer state. SI units throughout.
//
// Coordinates: q = [dx_1, dy_1, (dL_1), dx_2, dy_2, (dL_2), ...]: each segment has the two
// bending coordinates (half-differences of opposite arc lengths, m) and, when
// `elongation` is set, the elongation dL (m, length L0 + dL).
// Segments are numbered 0..n-1 in code (the CLIs and the paper say 1..n); frame S_0 is the
// base, S_{i+1} the tip frame of segment i.

#include <glog/logging.h>

#include <string>
#include <vector>

#include "problems/eigen_types.h"

namespace softdob {

enum class InputModel {
  // Two paired internal torques per segment (the paper's simulations), u_i in N m:
  // A_i = J_i^T, J_i the map from (dx_i', dy_i') to the angular velocity of S_{i+1}
  // relative to S_i about the local x, y bending axes.
  kPairedTorques,
  // Four fluidic chambers per segment (the paper's arm), u in Pa. Chamber k sits at angle
  // phi_k = k * 90 deg from the local x axis at the segment's radius; inflating it
  // lengthens that side. Pressure work p dV on PCC fibre lengths (linear in dx, dy, dL:
  // l_k = L0 + dL + cos(phi_k) dx + sin(phi_k) dy) gives the constant map
  // tau = (slope * gain_k / d) [cos phi_k, sin phi_k, 1] p_k (the 1 on dL, with elongation),
  // where slope is the bending moment per pressure (the paper: 180.682 N mm / bar).
  kChambers,
};

const char* InputModelName(InputModel m);

template <typename T>
struct SegmentTpl {
  T rest_length = T(0.1);  // L0 [m]
  T radius = T(0.1);       // d [m], the radius at which dx, dy are measured
  T mass = T(0.1);         // [kg], uniform along the segment
  bool elongation = false;  // third coordinate dL
  // Stiffening at large bending, c >= 0: the bending force on (dx, dy) is
  // K_aa (1 + c theta^2) (dx, dy) with theta^2 = (dx^2 + dy^2) / d^2 (K_aa the diagonal of
  // K at dx), from the potential 1/2 q^T K q + 1/4 K_aa c d^2 theta^4. Nominal models: 0.
  T stiffening = T(0);
};

template <typename T>
struct ModelTpl {
  std::string name;
  std::vector<SegmentTpl<T>> segments;
  MatrixX<T> stiffness;  // K, nq x nq [N/m]
  MatrixX<T> damping;    // D, nq x nq [N s/m], symmetric positive semi-definite
  Vector3<T> gravity = Vector3<T>(T(0), T(0), T(9.81));  // [m/s^2] in S_0 (hanging arm)
  InputModel input_model = InputModel::kPairedTorques;
  T chamber_moment_slope = T(0);  // [N m / Pa], kChambers only
  std::vector<T> chamber_gain;    // one per chamber (4 n), kChambers only; default 1
  // Gauss-Legendre rule on [0, 1] for the mass integrals (see ChooseQuadrature).
  std::vector<double> quad_nodes;
  std::vector<double> quad_weights;

  int num_segments() const { return static_cast<int>(segments.size()); }
  int dofs(int i) const { return segments[i].elongation ? 3 : 2; }
  // Index of segment i's first coordinate in q.
  int offset(int i) const {
    int o = 0;
    for (int j = 0; j < i; ++j) o += dofs(j);
    return o;
  }
  int nq() const { return offset(num_segments()); }
  int inputs_per_segment() const { return input_model == InputModel::kChambers ? 4 : 2; }
  int nu() const { return inputs_per_segment() * num_segments(); }

  // The same model with every parameter converted to scalar type U.
  template <typename U>
  ModelTpl<U> cast() const {
    ModelTpl<U> m;
    m.name = name;
    for (const auto& s : segments) {
      m.segments.push_back({U(s.rest_length), U(s.radius), U(s.mass), s.elongation,
                            U(s.stiffening)});
    }
    m.stiffness = stiffness.template cast<U>();
    m.damping = damping.template cast<U>();
    m.gravity = gravity.template cast<U>();
    m.input_model = input_model;
    m.chamber_moment_slope = U(chamber_moment_slope);
    for (const auto& g : chamber_gain) m.chamber_gain.push_back(U(g));
    m.quad_nodes = quad_nodes;
    m.quad_weights = quad_weights;
    return m;
  }
};

using Model = ModelTpl<double>;
using Segment = SegmentTpl<double>;

// Returns an empty string when the model is consistent, else what is wrong (sizes
// "expected N, got M", non-positive length/radius/mass, K or D not symmetric, D not
// positive definite, missing quadrature).
std::string ValidateModel(const Model& model);

// The Gauss-Legendre rule with `points` nodes on [0, 1] (Newton on Legendre polynomials).
void GaussLegendre01(int points, std::vector<double>* nodes, std::vector<double>* weights);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_ROBOT_MODEL_H_
