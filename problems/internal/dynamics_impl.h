#ifndef SOFTDOB_PROBLEMS_INTERNAL_DYNAMICS_IMPL_H_
#define SOFTDOB_PROBLEMS_INTERNAL_DYNAMICS_IMPL_H_

// Template definitions for dynamics.h. Include only from the .cc files that instantiate
// them. See dynamics.h for the method.

#include <glog/logging.h>

#include <vector>

#include "problems/dynamics.h"
#include "problems/internal/kinematics_impl.h"

namespace softdob {
namespace internal {

// Position p (S_0) and own-coordinate Jacobian J (first dofs columns) of the point at
// fraction s of segment i, given the chain kinematics.
template <typename T, typename P>
void CalcNodePoint(const ModelTpl<P>& model, const VectorX<T>& q, const KinematicsTpl<T>& kin,
                   int i, double s, Vector3<T>* p, Matrix3<T>* J) {
  const int a0 = model.offset(i);
  const int c = model.dofs(i);
  const auto& seg = model.segments[i];
  const T dL = c == 3 ? q[a0 + 2] : T(0);
  SegmentPose<T> pose;
  CalcSegmentPose<T>(q[a0], q[a0 + 1], T(seg.rest_length) + dL, T(seg.radius), T(s), true,
                     &pose, /*rotation_derivatives=*/false);
  *p = kin.o[i] + kin.R[i] * pose.t;
  J->setZero();
  for (int k = 0; k < c; ++k) J->col(k) = kin.R[i] * pose.dt[k];
}

// Mass moments of one segment about the S_0 origin and its own-coordinate integrals.
template <typename T>
struct SegmentMass {
  T m = T(0);                               // mass
  Vector3<T> h = Vector3<T>::Zero();        // sum m p (first moment)
  Matrix3<T> Pi = Matrix3<T>::Zero();       // sum m (|p|^2 I - p p^T)
  Matrix3<T> Jsum = Matrix3<T>::Zero();     // sum m J      (3 x dofs)
  Matrix3<T> pxJ = Matrix3<T>::Zero();      // sum m p x J  (3 x dofs)
  Matrix3<T> own = Matrix3<T>::Zero();      // sum m J^T J  (dofs x dofs)

  void AddComposite(const SegmentMass& o) {
    m += o.m;
    h += o.h;
    Pi += o.Pi;
  }
};

// Adds the point mass mw at p, with own-coordinate Jacobian J (first c columns), to sm.
// gravity_only: only what G needs (m, h, Jsum; Pi, pxJ and own stay zero), about half
// the work, which matters for the Jet passes of identification.
template <typename T>
void AccumulatePointMass(const T& mw, const Vector3<T>& p, const Matrix3<T>& J, int c,
                         bool own_terms, SegmentMass<T>* sm, bool gravity_only = false) {
  sm->m += mw;
  sm->h += mw * p;
  if (gravity_only) {
    for (int b = 0; b < c; ++b) sm->Jsum.col(b) += mw * J.col(b);
    return;
  }
  sm->Pi += mw * (p.squaredNorm() * Matrix3<T>::Identity() - p * p.transpose());
  if (!own_terms) return;
  for (int b = 0; b < c; ++b) {
    sm->Jsum.col(b) += mw * J.col(b);
    sm->pxJ.col(b) += mw * p.cross(J.col(b));
    for (int a = 0; a <= b; ++a) {
      sm->own(a, b) += mw * J.col(a).dot(J.col(b));
      sm->own(b, a) = sm->own(a, b);
    }
  }
}

template <typename T, typename P>
void CalcSegmentMasses(const ModelTpl<P>& model, const VectorX<T>& q,
                       const KinematicsTpl<T>& kin, bool own_terms,
                       std::vector<SegmentMass<T>>* segs, bool gravity_only = false) {
  const int n = model.num_segments();
  CHECK(!model.quad_nodes.empty()) << "model has no quadrature rule: call ChooseQuadrature";
  segs->assign(n, SegmentMass<T>());
  for (int i = 0; i < n; ++i) {
    for (size_t k = 0; k < model.quad_nodes.size(); ++k) {
      Vector3<T> p;
      Matrix3<T> J;
      CalcNodePoint(model, q, kin, i, model.quad_nodes[k], &p, &J);
      AccumulatePointMass(T(model.segments[i].mass) * model.quad_weights[k], p, J,
                          model.dofs(i), own_terms, &(*segs)[i], gravity_only);
    }
  }
}

// Composite moments of all segments strictly beyond segment i, i = 0..n-1.
template <typename T>
void CompositeBeyond(const std::vector<SegmentMass<T>>& segs, std::vector<SegmentMass<T>>* c) {
  const int n = static_cast<int>(segs.size());
  c->assign(n, SegmentMass<T>());
  for (int i = n - 2; i >= 0; --i) {
    (*c)[i] = (*c)[i + 1];
    (*c)[i].AddComposite(segs[i + 1]);
  }
}

// B from the twists (6 x nq) and the segments' mass moments (see dynamics.h).
template <typename T, typename P>
void AssembleMassMatrix(const ModelTpl<P>& model, const Matrix6X<T>& twist,
                        const std::vector<SegmentMass<T>>& segs,
                        const std::vector<SegmentMass<T>>& comp, MatrixX<T>* B) {
  const int n = model.num_segments();
  const int nq = model.nq();
  B->setZero(nq, nq);
  for (int k = 0; k < n; ++k) {
    const int ok = model.offset(k);
    const int ck = model.dofs(k);
    const SegmentMass<T>& mc = comp[k];
    for (int b = 0; b < ck; ++b) {
      const int col = ok + b;
      const Vector3<T> v = twist.template block<3, 1>(0, col);
      const Vector3<T> w = twist.template block<3, 1>(3, col);
      // Mc xi_b: the rigidly moved mass beyond segment k.
      const Vector3<T> f_top = mc.m * v + w.cross(mc.h);
      const Vector3<T> f_bot = mc.h.cross(v) + mc.Pi * w;
      for (int a = 0; a <= b; ++a) {  // upper triangle, mirrored: B exactly symmetric
        const int row = ok + a;
        const T val = twist.template block<3, 1>(0, row).dot(f_top) +
                      twist.template block<3, 1>(3, row).dot(f_bot) + segs[k].own(a, b);
        (*B)(row, col) = val;
        (*B)(col, row) = val;
      }
      // Earlier coordinates see segment k's own points too.
      const Vector3<T> g_top = f_top + segs[k].Jsum.col(b);
      const Vector3<T> g_bot = f_bot + segs[k].pxJ.col(b);
      for (int row = 0; row < ok; ++row) {
        const T val = twist.template block<3, 1>(0, row).dot(g_top) +
                      twist.template block<3, 1>(3, row).dot(g_bot);
        (*B)(row, col) = val;
        (*B)(col, row) = val;
      }
    }
  }
}

// G from the twists and the mass moments: G_a = -g . sum m dp/dq_a.
template <typename T, typename P>
void AssembleGravity(const ModelTpl<P>& model, const Matrix6X<T>& twist,
                     const std::vector<SegmentMass<T>>& segs,
                     const std::vector<SegmentMass<T>>& comp, VectorX<T>* G) {
  const Vector3<T> g = model.gravity.template cast<T>();
  G->setZero(model.nq());
  for (int j = 0; j < model.num_segments(); ++j) {
    const int oj = model.offset(j);
    for (int k = 0; k < model.dofs(j); ++k) {
      const int a = oj + k;
      const Vector3<T> v = twist.template block<3, 1>(0, a);
      const Vector3<T> w = twist.template block<3, 1>(3, a);
      (*G)[a] = -g.dot(comp[j].m * v + w.cross(comp[j].h) + segs[j].Jsum.col(k));
    }
  }
}

// Kinematics, each segment's mass moments and the composites beyond each segment: what
// B and G are assembled from.
template <typename T, typename P>
void CalcMassMoments(const ModelTpl<P>& model, const VectorX<T>& q, KinematicsTpl<T>* kin,
                     std::vector<SegmentMass<T>>* segs, std::vector<SegmentMass<T>>* comp) {
  CalcKinematics(model, q, kin);
  CalcSegmentMasses(model, q, *kin, true, segs);
  CompositeBeyond(*segs, comp);
}

}  // namespace internal

template <typename T, typename P>
void CalcMassMatrix(const ModelTpl<P>& model, const VectorX<T>& q, MatrixX<T>* B) {
  KinematicsTpl<T> kin;
  std::vector<internal::SegmentMass<T>> segs, comp;
  internal::CalcMassMoments(model, q, &kin, &segs, &comp);
  internal::AssembleMassMatrix(model, kin.twist, segs, comp, B);
}

template <typename T, typename P>
void CalcGravityForces(const ModelTpl<P>& model, const VectorX<T>& q, VectorX<T>* G) {
  KinematicsTpl<T> kin;
  std::vector<internal::SegmentMass<T>> segs, comp;
  CalcKinematics(model, q, &kin);
  internal::CalcSegmentMasses(model, q, kin, true, &segs, /*gravity_only=*/true);
  internal::CompositeBeyond(segs, &comp);
  internal::AssembleGravity(model, kin.twist, segs, comp, G);
}

template <typename T, typename P>
void CalcActuationMatrix(const ModelTpl<P>& model, const VectorX<T>& q, MatrixX<T>* A) {
  const int n = model.num_segments();
  CHECK_EQ(q.size(), model.nq()) << "CalcActuationMatrix: expected " << model.nq()
                                 << ", got " << q.size();
  A->setZero(model.nq(), model.nu());
  if (model.input_model == InputModel::kPairedTorques) {
    for (int i = 0; i < n; ++i) {
      const int a0 = model.offset(i);
      const auto& seg = model.segments[i];
      const T dL = model.dofs(i) == 3 ? q[a0 + 2] : T(0);
      SegmentPose<T> local;
      CalcSegmentPose<T>(q[a0], q[a0 + 1], T(seg.rest_length) + dL, T(seg.radius), T(1), true,
                         &local);
      // A_i = J_i^T (docs/model.md, Actuation)
      A->template block<2, 2>(a0, 2 * i) = CalcBendingRateMap(local).transpose();
    }
    return;
  }
  CHECK_EQ(static_cast<int>(model.chamber_gain.size()), model.nu())
      << "chamber_gain: expected " << model.nu() << ", got " << model.chamber_gain.size();
  static constexpr double kCos[4] = {1.0, 0.0, -1.0, 0.0};
  static constexpr double kSin[4] = {0.0, 1.0, 0.0, -1.0};
  for (int i = 0; i < n; ++i) {
    const int a0 = model.offset(i);
    for (int k = 0; k < 4; ++k) {
      const int col = 4 * i + k;
      // tau = (slope gain_k / d) [cos phi_k, sin phi_k] p_k (pressure work on PCC fibres)
      const T g = T(model.chamber_moment_slope) * T(model.chamber_gain[col]) /
                  T(model.segments[i].radius);
      (*A)(a0, col) = g * kCos[k];
      (*A)(a0 + 1, col) = g * kSin[k];
      if (model.dofs(i) == 3) (*A)(a0 + 2, col) = g;
    }
  }
}

template <typename T, typename P>
void CalcElasticForces(const ModelTpl<P>& model, const VectorX<T>& q, VectorX<T>* f) {
  CHECK_EQ(q.size(), model.nq()) << "CalcElasticForces: expected " << model.nq() << ", got "
                                 << q.size();
  *f = model.stiffness.template cast<T>() * q;
  for (int i = 0; i < model.num_segments(); ++i) {
    const auto& seg = model.segments[i];
    if (seg.stiffening == P(0)) continue;
    const int a = model.offset(i);
    const T d = T(seg.radius);
    const T theta2 = (q[a] * q[a] + q[a + 1] * q[a + 1]) / (d * d);
    // K_aa c theta^2 (dx, dy)
    const T k = T(model.stiffness(a, a)) * T(seg.stiffening) * theta2;
    (*f)[a] += k * q[a];
    (*f)[a + 1] += k * q[a + 1];
  }
}

template <typename T, typename P>
T CalcPotentialEnergy(const ModelTpl<P>& model, const VectorX<T>& q) {
  KinematicsTpl<T> kin;
  CalcKinematics(model, q, &kin);
  std::vector<internal::SegmentMass<T>> segs;
  internal::CalcSegmentMasses(model, q, kin, false, &segs);
  T v = T(0.5) * q.dot(model.stiffness.template cast<T>() * q);
  for (int i = 0; i < model.num_segments(); ++i) {
    const auto& seg = model.segments[i];
    if (seg.stiffening == P(0)) continue;
    const int a = model.offset(i);
    const T d = T(seg.radius);
    const T theta2 = (q[a] * q[a] + q[a + 1] * q[a + 1]) / (d * d);
    // 1/4 K_aa c d^2 theta^4
    v += T(0.25) * T(model.stiffness(a, a)) * T(seg.stiffening) * d * d * theta2 * theta2;
  }
  const Vector3<T> g = model.gravity.template cast<T>();
  for (const auto& s : segs) v -= g.dot(s.h);
  return v;
}

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_INTERNAL_DYNAMICS_IMPL_H_
