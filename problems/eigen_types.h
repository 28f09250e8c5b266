#ifndef SOFTDOB_PROBLEMS_EIGEN_TYPES_H_
#define SOFTDOB_PROBLEMS_EIGEN_TYPES_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace softdob {

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Vector6 = Eigen::Matrix<T, 6, 1>;
template <typename T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using MatrixX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using Matrix3X = Eigen::Matrix<T, 3, Eigen::Dynamic>;
template <typename T>
using Matrix6X = Eigen::Matrix<T, 6, Eigen::Dynamic>;

// [v]x: the skew-symmetric matrix with [v]x w = v x w.
template <typename T>
Matrix3<T> Skew(const Vector3<T>& v) {
  Matrix3<T> m;
  m << T(0), -v[2], v[1], v[2], T(0), -v[0], -v[1], v[0], T(0);
  return m;
}

// The axial vector of (the skew-symmetric part of) W: Skew(Axial(W)) = (W - W^T) / 2.
template <typename T>
Vector3<T> Axial(const Matrix3<T>& w) {
  return Vector3<T>((w(2, 1) - w(1, 2)) / T(2), (w(0, 2) - w(2, 0)) / T(2),
                    (w(1, 0) - w(0, 1)) / T(2));
}

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_EIGEN_TYPES_H_
