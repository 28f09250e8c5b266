#ifndef SOFTDOB_PROBLEMS_DYNAMICS_H_
#define SOFTDOB_PROBLEMS_DYNAMICS_H_

// Full dynamics of a PCC robot, the paper's eq. (1):
//     B(q) qdd + C(q, qd) qd + K q + D qd + G(q) = A(q) u + tau_ext,
// with B(q) = sum_i m_i int_0^1 Jv(s)^T Jv(s) ds (mass uniform along each segment,
// Gauss-Legendre rule of the model), G = dV/dq for V = -sum_i m_i int_0^1 g . p(s) ds, and
// C qd = sum_i m_i int Jv^T (dJv/dt) qd ds (the velocity-product part of int Jv^T a dm;
// with this factorisation Bdot - 2C = sum m int (Jdot^T J - J^T Jdot) is skew-symmetric).
//
// The implementation never forms per-point Jacobians: each segment's mass moments (mass,
// first moment, second moment about the S_0 origin) form a 6x6 spatial inertia, summed
// from the tip into composite inertias, and B_ab = xi_a^T Mc xi_b + own-segment terms
// (the composite-rigid-body idea, adapted to segments that bend). Cost: O(n^2) for B,
// O(n) for G and C qd (C qd uses one ceres::Jet<double, 1> pass along qd).
//
// Templates are defined in dynamics_impl.h and instantiated in dynamics.cc for double
// (and for ceres::Jet<double, 1>).

#include <ceres/jet.h>

#include "problems/kinematics.h"
#include "problems/robot_model.h"

#include <vector>

namespace softdob {

// B(q): nq x nq, symmetric positive definite [kg].
template <typename T, typename P>
void CalcMassMatrix(const ModelTpl<P>& model, const VectorX<T>& q, MatrixX<T>* B);

// G(q): nq, generalised gravity forces [N] (gravity vector of the model).
template <typename T, typename P>
void CalcGravityForces(const ModelTpl<P>& model, const VectorX<T>& q, VectorX<T>* G);

// A(q): nq x nu, the input map of the model's InputModel (robot_model.h).
template <typename T, typename P>
void CalcActuationMatrix(const ModelTpl<P>& model, const VectorX<T>& q, MatrixX<T>* A);

// Elastic forces K q plus the segments' stiffening terms (robot_model.h) [N].
template <typename T, typename P>
void CalcElasticForces(const ModelTpl<P>& model, const VectorX<T>& q, VectorX<T>* f);

// Potential energy V(q) = gravity + elastic (1/2 q^T K q + stiffening) [J].
template <typename T, typename P>
T CalcPotentialEnergy(const ModelTpl<P>& model, const VectorX<T>& q);

namespace internal {
template <typename T>
struct SegmentMass;
}  // namespace internal

// Reusable scratch memory: with it, the calls below allocate nothing after the first call
// for a given model size (for online observers and the simulator's inner loop).
struct DynamicsWorkspace {
  DynamicsWorkspace();
  ~DynamicsWorkspace();
  Kinematics kin;
  std::vector<internal::SegmentMass<double>> segs;
  std::vector<internal::SegmentMass<double>> comp;
  // For the Jet pass of CalcDynamicsTerms.
  VectorX<ceres::Jet<double, 1>> qj;
  KinematicsTpl<ceres::Jet<double, 1>> kinj;
  std::vector<Vector6<double>> force;
  std::vector<Vector3<double>> own_bias;
};

// G(q) and A(q) with a workspace (allocation-free after the first call).
void CalcGravityForces(const Model& model, const Eigen::VectorXd& q, DynamicsWorkspace* ws,
                       Eigen::VectorXd* G);
void CalcActuationMatrix(const Model& model, const Eigen::VectorXd& q, DynamicsWorkspace* ws,
                         Eigen::MatrixXd* A);

// Everything the simulator needs at (q, qd), from one shared kinematics pass.
struct DynamicsTerms {
  Eigen::MatrixXd B;    // nq x nq
  Eigen::VectorXd Cqd;  // nq, C(q, qd) qd
  Eigen::VectorXd G;    // nq
  Eigen::MatrixXd A;    // nq x nu
};
void CalcDynamicsTerms(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       DynamicsTerms* terms);
void CalcDynamicsTerms(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       DynamicsWorkspace* ws, DynamicsTerms* terms);

// C(q, qd) qd alone [N].
Eigen::VectorXd CalcCoriolisForces(const Model& model, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& qd);

// The matrix C(q, qd) = sum_i m_i int Jv^T dJv/dt ds (reference implementation, O(n^3),
// for tests: Bdot - 2C is skew-symmetric and C(q, qd) qd == CalcCoriolisForces).
Eigen::MatrixXd CalcCoriolisMatrix(const Model& model, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& qd);

// Kinetic energy 1/2 qd^T B(q) qd [J].
double CalcKineticEnergy(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

// qdd from eq. (1) given u (nu) and tau_ext (nq); solves with B's Cholesky factor.
Eigen::VectorXd CalcForwardDynamics(const Model& model, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& qd, const Eigen::VectorXd& u,
                                    const Eigen::VectorXd& tau_ext);

// Picks the number of Gauss-Legendre points by a convergence test: the smallest count for
// which B and G at strongly bent probe configurations (bending angles up to
// max_angle rad per segment) change by less than rel_tol (relative, max-norm) when one
// more point is added. Writes model->quad_nodes/weights and returns the count.
int ChooseQuadrature(Model* model, double max_angle = 3.2, double rel_tol = 1e-12);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_DYNAMICS_H_
