#ifndef SOFTDOB_PROBLEMS_INTERNAL_KINEMATICS_IMPL_H_
#define SOFTDOB_PROBLEMS_INTERNAL_KINEMATICS_IMPL_H_

// Template definitions for kinematics.h. Include only from the .cc files that
// instantiate them.

#include <glog/logging.h>

#include "problems/kinematics.h"

namespace softdob {

template <typename T, typename P>
void CalcKinematics(const ModelTpl<P>& model, const VectorX<T>& q, KinematicsTpl<T>* kin) {
  const int n = model.num_segments();
  const int nq = model.nq();
  CHECK_EQ(q.size(), nq) << "CalcKinematics: q has the wrong size: expected " << nq
                         << ", got " << q.size();
  kin->R.resize(n + 1);
  kin->o.resize(n + 1);
  kin->local.resize(n);
  kin->twist.resize(6, nq);
  kin->R[0].setIdentity();
  kin->o[0].setZero();
  int a = 0;
  for (int i = 0; i < n; ++i) {
    const auto& seg = model.segments[i];
    const int c = model.dofs(i);
    const T dL = c == 3 ? q[a + 2] : T(0);
    SegmentPose<T>& local = kin->local[i];
    CalcSegmentPose<T>(q[a], q[a + 1], T(seg.rest_length) + dL, T(seg.radius), T(1), true,
                       &local);
    const Matrix3<T>& Ri = kin->R[i];
    const Vector3<T>& oi = kin->o[i];
    for (int k = 0; k < c; ++k, ++a) {
      // Local twist: W = dR R^T (skew), v = dt - w x t; then into S_0.
      const Vector3<T> w_loc = Axial<T>(local.dR[k] * local.R.transpose());
      const Vector3<T> v_loc = local.dt[k] - w_loc.cross(local.t);
      const Vector3<T> w = Ri * w_loc;
      kin->twist.template block<3, 1>(3, a) = w;
      kin->twist.template block<3, 1>(0, a) = Ri * v_loc - w.cross(oi);
    }
    kin->R[i + 1] = Ri * local.R;
    kin->o[i + 1] = oi + Ri * local.t;
  }
}

template <typename T, typename P>
Vector3<T> CalcBodyPoint(const ModelTpl<P>& model, const VectorX<T>& q,
                         const KinematicsTpl<T>& kin, int segment,
                         const std::type_identity_t<T>& s,
                         std::type_identity_t<Matrix3X<T>>* Jv,
                         std::type_identity_t<Matrix3X<T>>* Jw,
                         std::type_identity_t<Matrix3<T>>* R) {
  CHECK_GE(segment, 0);
  CHECK_LT(segment, model.num_segments()) << "segment index out of range";
  const int a0 = model.offset(segment);
  const int c = model.dofs(segment);
  const auto& seg = model.segments[segment];
  const T dL = c == 3 ? q[a0 + 2] : T(0);
  const bool derivs = Jv != nullptr || Jw != nullptr;
  SegmentPose<T> pose;
  CalcSegmentPose<T>(q[a0], q[a0 + 1], T(seg.rest_length) + dL, T(seg.radius), s, derivs,
                     &pose);
  const Matrix3<T>& Ri = kin.R[segment];
  const Vector3<T> p = kin.o[segment] + Ri * pose.t;
  if (R != nullptr) *R = Ri * pose.R;
  if (!derivs) return p;
  const int nq = model.nq();
  if (Jv != nullptr) Jv->setZero(3, nq);
  if (Jw != nullptr) Jw->setZero(3, nq);
  for (int a = 0; a < a0; ++a) {
    const Vector3<T> v = kin.twist.template block<3, 1>(0, a);
    const Vector3<T> w = kin.twist.template block<3, 1>(3, a);
    if (Jv != nullptr) Jv->col(a) = v + w.cross(p);
    if (Jw != nullptr) Jw->col(a) = w;
  }
  for (int k = 0; k < c; ++k) {
    if (Jv != nullptr) Jv->col(a0 + k) = Ri * pose.dt[k];
    if (Jw != nullptr) Jw->col(a0 + k) = Ri * Axial<T>(pose.dR[k] * pose.R.transpose());
  }
  return p;
}

template <typename T>
Eigen::Matrix<T, 2, 2> CalcBendingRateMap(const SegmentPose<T>& local) {
  Eigen::Matrix<T, 2, 2> J;
  for (int k = 0; k < 2; ++k) {
    const Vector3<T> w = Axial<T>(local.dR[k] * local.R.transpose());
    J(0, k) = w[0];
    J(1, k) = w[1];
  }
  return J;
}

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_INTERNAL_KINEMATICS_IMPL_H_
