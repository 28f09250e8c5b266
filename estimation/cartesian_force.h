#ifndef SOFTDOB_ESTIMATION_CARTESIAN_FORCE_H_
#define SOFTDOB_ESTIMATION_CARTESIAN_FORCE_H_

// Cartesian contact forces from configuration-space estimates (docs/paper.md, Cartesian forces):
//     f = pinv(Jc^T) tau_hat,
// Jc (3 x nq) the translational Jacobian of an assumed contact point (segment, s) in S_0,
// i.e. the least-squares solution of Jc^T f = tau_hat (which holds exactly when the load
// is one point force at that point). Jc^T is rank deficient in general (straight
// segments cannot stretch without an elongation coordinate; points near the base move
// little), and an undamped inverse there gives huge, "totally faulty" forces. Two
// regularised pseudo-inverses, through Eigen's JacobiSVD Jc = U S V^T:
//   kTruncated: f = U S^+ V^T tau, singular values below rel_tol * s_max dropped;
//   kDamped:    f = U diag(s / (s^2 + lambda^2)) V^T tau (damped least squares).
// The residual ||Jc^T f - tau_hat|| says how much of tau_hat a single force at that point
// cannot explain (another contact point, or a torque).

#include <Eigen/Core>
#include <Eigen/SVD>
#include <string>
#include <vector>

#include "problems/kinematics.h"
#include "problems/robot_model.h"

namespace softdob {

struct CartesianMapOptions {
  enum class Method { kTruncated, kDamped };
  Method method = Method::kTruncated;
  // kTruncated: relative singular-value cut-off. 1e-2: in the paper's Simulation 2 the
  // contact point's weakest direction has s3/s1 in (0.01, 0.05) at rest (kept), while
  // near the straight pose s3/s1 -> 0 and a cut-off of 1e-3 lets f spike to ~100 N.
  double rel_tol = 1e-2;
  double damping = 1e-3;  // kDamped: lambda (dimensionless, like Jc [m/m])
  bool IsValid(std::string* error) const;
};

struct CartesianForce {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N], S_0
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // contact point [m], S_0
  Eigen::Vector3d singular_values = Eigen::Vector3d::Zero();  // of Jc, descending
  int rank = 0;                 // singular values kept (kTruncated) / above rel_tol
  double residual_norm = 0.0;   // ||Jc^T f - tau_hat|| [N]
};

// Reusable mapper (allocation-free after the first call for a given model).
class CartesianForceMapper {
 public:
  // Throws InputError on invalid options.
  CartesianForceMapper(const Model& model, const CartesianMapOptions& options = {});
  // The force at body point (segment 0..n-1, s in [0, 1]) explaining tau_hat (nq) at q (nq).
  // CHECKs ranges and sizes.
  CartesianForce Map(const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat, int segment,
                     double s);
  // One force per segment tip (s = 1), each mapped independently (one contact assumed).
  void MapTips(const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat,
               std::vector<CartesianForce>* forces);

 private:
  CartesianForce MapWithKinematics(const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat,
                                   int segment, double s);
  Model model_;
  CartesianMapOptions options_;
  Kinematics kin_;
  // The SVD of Jc: on a 3 x nq matrix whose column count is bounded at compile time for
  // models of up to kMaxBoundedCoordinates coordinates, so that Eigen's JacobiSVD (its QR
  // preconditioner) keeps its temporaries on the stack: Map allocates nothing (tested in
  // tests/estimation/allocation_test.cc); the same algorithm, the same numbers. Larger
  // models, and those with fewer than 3 coordinates (a 3 x 2 Jc, where the bounded SVD's
  // preconditioner has no fixed-size workspace), use the dynamic SVD, which allocates.
  static constexpr int kMaxBoundedCoordinates = 96;
  static constexpr bool UseBoundedSvd(int nq) { return nq >= 3 && nq <= kMaxBoundedCoordinates; }
  using BoundedJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxBoundedCoordinates>;
  template <typename Svd>
  void MapWithSvd(Svd* svd, const Eigen::VectorXd& tau_hat, CartesianForce* out);
  Eigen::Matrix3Xd jv_;
  BoundedJacobian jv_bounded_;
  Eigen::JacobiSVD<BoundedJacobian> svd_bounded_;
  Eigen::JacobiSVD<Eigen::Matrix3Xd> svd_;
  Eigen::VectorXd vt_tau_, residual_;
};

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_CARTESIAN_FORCE_H_
