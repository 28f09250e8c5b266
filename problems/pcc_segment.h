#ifndef SOFTDOB_PROBLEMS_PCC_SEGMENT_H_
#define SOFTDOB_PROBLEMS_PCC_SEGMENT_H_

// Kinematics of one piecewise-constant-curvature (PCC) segment, the paper's Sec. II
// (formulas in docs/model.md, Kinematics), templated on the scalar type T (double or ceres::Jet).
//
// With a = dx/d, b = dy/d (bending angle components, d the cross-section radius),
// u = a^2 + b^2 = (D/d)^2 and the two smooth functions
//     alpha(u) = sin(sqrt u) / sqrt u,      beta(u) = (1 - cos(sqrt u)) / u,
// the printed transform is
//     R = [[1 - beta a^2, -beta a b,     -alpha a   ],
//          [-beta a b,    1 - beta b^2,  -alpha b   ],
//          [alpha a,      alpha b,       1 - beta u ]],
//     t = L [-beta a, -beta b, alpha],
// where S/D = alpha/d and C/D^2 = -beta/d^2 were substituted. Written this way every entry
// is a polynomial in (a, b) times a function of u, so there is no division by D: alpha and
// beta switch to their Taylor series for u < kSeriesThreshold (as Sophus' SO3::exp and
// ceres/rotation.h do near zero angle), which makes values AND ceres::Jet derivatives exact
// and finite at q = 0 and at |q| = 1e-12. Other soft-robot codes clamp D at 1e-4 instead
// and are wrong near straight.
//
// Sign convention (kept as printed, see docs/model.md, Sign conventions): dx > 0 bends the segment
// toward -x of its base frame.
//
// A point at fraction s in [0, 1] of the segment uses (s dx, s dy) and length s L.

#include <cmath>

#include "problems/eigen_types.h"

namespace softdob {

// Below this u = theta^2 the series are used; their truncation error there is below
// u^7 / 15! ~ 1e-19 and the closed forms' cancellation error above it is below 1e-14.
inline constexpr double kSeriesThreshold = 0.1;

// alpha(u), beta(u) and their derivatives d alpha/du, d beta/du (see file comment).
template <typename T>
void CalcBendingFunctions(const T& u, T* alpha, T* beta, T* dalpha, T* dbeta) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (u < T(kSeriesThreshold)) {
    // alpha = sum_k (-u)^k / (2k+1)!, beta = sum_k (-u)^k / (2k+2)!.
    static constexpr double kA[] = {1.0,           -1.0 / 6.0,        1.0 / 120.0,
                                    -1.0 / 5040.0, 1.0 / 362880.0,    -1.0 / 39916800.0,
                                    1.0 / 6227020800.0};
    static constexpr double kB[] = {0.5,            -1.0 / 24.0,       1.0 / 720.0,
                                    -1.0 / 40320.0, 1.0 / 3628800.0,   -1.0 / 479001600.0,
                                    1.0 / 87178291200.0};
    constexpr int kTerms = 7;
    T a = T(kA[kTerms - 1]);
    T b = T(kB[kTerms - 1]);
    T da = T((kTerms - 1) * kA[kTerms - 1]);
    T db = T((kTerms - 1) * kB[kTerms - 1]);
    for (int k = kTerms - 2; k >= 0; --k) {
      a = a * u + kA[k];
      b = b * u + kB[k];
      if (k >= 1) {
        da = da * u + k * kA[k];
        db = db * u + k * kB[k];
      }
    }
    *alpha = a;
    *beta = b;
    *dalpha = da;
    *dbeta = db;
    return;
  }
  const T theta = sqrt(u);
  const T s = sin(theta);
  const T c = cos(theta);
  *alpha = s / theta;
  *beta = (T(1) - c) / u;
  // d/du sin(th)/th = (cos th - alpha) / (2u); d/du (1 - cos th)/u = (alpha/2 - beta)/u.
  *dalpha = (c - *alpha) / (T(2) * u);
  *dbeta = (*alpha / T(2) - *beta) / u;
}

// Pose of the frame at fraction s of a segment in the segment's base frame, and optionally
// its partial derivatives with respect to the segment's coordinates (dx, dy, dL).
template <typename T>
struct SegmentPose {
  Matrix3<T> R;
  Vector3<T> t;
  Matrix3<T> dR[3];  // dR/d(dx), dR/d(dy), dR/d(dL) (the last is zero)
  Vector3<T> dt[3];  // dt/d(dx), dt/d(dy), dt/d(dL)
};

// dx, dy [m]: bending coordinates of the whole segment; length [m]: L0 + dL;
// radius [m]: d > 0; s: fraction of the segment in [0, 1].
template <typename T>
// rotation_derivatives = false leaves dR unset (only t and dt are needed for a point's
// Jacobian, e.g. by the mass integrals).
void CalcSegmentPose(const T& dx, const T& dy, const T& length, const T& radius,
                     const T& s, bool with_derivatives, SegmentPose<T>* pose,
                     bool rotation_derivatives = true) {
  const T v[2] = {s * dx / radius, s * dy / radius};
  const T u = v[0] * v[0] + v[1] * v[1];
  const T ls = s * length;
  T alpha, beta, dalpha, dbeta;
  CalcBendingFunctions(u, &alpha, &beta, &dalpha, &dbeta);
  Matrix3<T>& R = pose->R;
  R(0, 0) = T(1) - beta * v[0] * v[0];
  R(0, 1) = -beta * v[0] * v[1];
  R(0, 2) = -alpha * v[0];
  R(1, 0) = R(0, 1);
  R(1, 1) = T(1) - beta * v[1] * v[1];
  R(1, 2) = -alpha * v[1];
  R(2, 0) = alpha * v[0];
  R(2, 1) = alpha * v[1];
  R(2, 2) = T(1) - beta * u;
  // t = L [-beta a, -beta b, alpha]
  pose->t = Vector3<T>(-ls * beta * v[0], -ls * beta * v[1], ls * alpha);
  if (!with_derivatives) return;
  // d/dv_k of each entry (u_k = du/dv_k = 2 v_k), then the chain rule dv_k/d(dx_k) = s/d.
  const T ds = s / radius;
  for (int k = 0; k < 2; ++k) {
    const T uk = T(2) * v[k];
    Matrix3<T>& dR = pose->dR[k];
    for (int i = 0; i < 2 && rotation_derivatives; ++i) {
      for (int j = 0; j < 2; ++j) {
        // d(delta_ij - beta v_i v_j)
        T d = -dbeta * uk * v[i] * v[j];
        if (i == k) d -= beta * v[j];
        if (j == k) d -= beta * v[i];
        dR(i, j) = d * ds;
      }
      // d(-alpha v_i) and d(alpha v_i)
      T d = dalpha * uk * v[i];
      if (i == k) d += alpha;
      dR(i, 2) = -d * ds;
      dR(2, i) = d * ds;
    }
    // d(1 - beta u)
    if (rotation_derivatives) dR(2, 2) = -(dbeta * uk * u + beta * uk) * ds;
    Vector3<T>& dt = pose->dt[k];
    for (int i = 0; i < 2; ++i) {
      T d = dbeta * uk * v[i];
      if (i == k) d += beta;
      dt[i] = -ls * d * ds;
    }
    dt[2] = ls * dalpha * uk * ds;
  }
  pose->dR[2].setZero();
  pose->dt[2] = Vector3<T>(-s * beta * v[0], -s * beta * v[1], s * alpha);
}

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_PCC_SEGMENT_H_
