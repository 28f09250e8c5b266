#ifndef SOFTDOB_PROBLEMS_KINEMATICS_H_
#define SOFTDOB_PROBLEMS_KINEMATICS_H_

// Forward kinematics of a serial PCC robot: the chain of segment frames S_0..S_n, body
// points (segment i, fraction s) and their Jacobians, templated on the scalar type.
// Definitions are in kinematics_impl.h; kinematics.cc instantiates them for double and
// ceres::Jet<double, 1> (include kinematics_impl.h in one .cc to instantiate other Jets).
//
// Derivatives are propagated as twists: perturbing coordinate a of segment j moves every
// point p beyond that segment rigidly, dp/dq_a = v_a + w_a x p, with (v_a, w_a) in S_0
// built from the segment's analytic dR/dq, dt/dq (pcc_segment.h). Points on segment j
// itself move with the segment's own derivative at their fraction s.

#include <type_traits>
#include <vector>

#include "problems/eigen_types.h"
#include "problems/pcc_segment.h"
#include "problems/robot_model.h"

namespace softdob {

template <typename T>
struct KinematicsTpl {
  std::vector<Matrix3<T>> R;          // n + 1: orientation of S_i in S_0
  std::vector<Vector3<T>> o;          // n + 1: origin of S_i in S_0 [m]
  std::vector<SegmentPose<T>> local;  // n: pose of S_{i+1} in S_i, with derivatives
  Matrix6X<T> twist;                  // 6 x nq: (v_a [m/m], w_a [rad/m]) in S_0
};
using Kinematics = KinematicsTpl<double>;

// Fills `kin` for configuration q (size nq). CHECKs sizes ("expected N, got M").
template <typename T, typename P>
void CalcKinematics(const ModelTpl<P>& model, const VectorX<T>& q, KinematicsTpl<T>* kin);

// Position [m] in S_0 of the point at fraction s in [0, 1] of segment i (0-based), and
// optionally its translational (Jv, 3 x nq) and rotational (Jw, 3 x nq, angular velocity
// of the local frame in S_0 axes) Jacobians and its orientation R (3 x 3, in S_0).
// Columns of segments beyond i are zero. Any output pointer may be null.
template <typename T, typename P>
Vector3<T> CalcBodyPoint(const ModelTpl<P>& model, const VectorX<T>& q,
                         const KinematicsTpl<T>& kin, int segment,
                         const std::type_identity_t<T>& s,
                         std::type_identity_t<Matrix3X<T>>* Jv = nullptr,
                         std::type_identity_t<Matrix3X<T>>* Jw = nullptr,
                         std::type_identity_t<Matrix3<T>>* R = nullptr);

// Relative angular-velocity map of segment i: J (2 x 2) with (w_x, w_y) of S_{i+1}
// relative to S_i, about S_i's x, y axes, = J (dx_i', dy_i'). A_i = J^T for paired
// torques (docs/model.md, Actuation; docs/paper.md, departure 7).
template <typename T>
Eigen::Matrix<T, 2, 2> CalcBendingRateMap(const SegmentPose<T>& local);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_KINEMATICS_H_
