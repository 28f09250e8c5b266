#include "problems/dynamics.h"

#include <ceres/jet.h>
#include <glog/logging.h>

#include <Eigen/Cholesky>

#include "problems/internal/dynamics_impl.h"

namespace softdob {
namespace {

using Jet1 = ceres::Jet<double, 1>;

// q + eps qd as Jets: the derivative part of anything computed from it is d/dt along
// the motion with qdd = 0.
void SeedAlong(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, VectorX<Jet1>* qj) {
  qj->resize(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    (*qj)[i].a = q[i];
    (*qj)[i].v[0] = qd[i];
  }
}

// One Jet pass along qd gives, per quadrature point, the position and own Jacobian (value
// parts: the mass moments for B and G) and the bias acceleration dJv/dt qd (derivative
// part of the point velocity, for C qd).
void CalcPointTerms(const Model& model, const VectorX<Jet1>& qj, const Eigen::VectorXd& qd,
                    const KinematicsTpl<Jet1>& kin, DynamicsWorkspace* ws, Eigen::VectorXd* cqd) {
  const int n = model.num_segments();
  const int nq = model.nq();
  ws->segs.assign(n, internal::SegmentMass<double>());
  ws->force.assign(n, Vector6<double>::Zero());
  ws->own_bias.assign(n, Vector3<double>::Zero());
  // Spatial velocity (v, w) in S_0 of the base frame S_i of each segment.
  Vector3<Jet1> v_frame = Vector3<Jet1>::Zero();
  Vector3<Jet1> w_frame = Vector3<Jet1>::Zero();
  for (int i = 0; i < n; ++i) {
    const int a0 = model.offset(i);
    const int c = model.dofs(i);
    for (size_t k = 0; k < model.quad_nodes.size(); ++k) {
      const double mw = model.segments[i].mass * model.quad_weights[k];
      Vector3<Jet1> p;
      Matrix3<Jet1> J;
      internal::CalcNodePoint(model, qj, kin, i, model.quad_nodes[k], &p, &J);
      Vector3<Jet1> vel = v_frame + w_frame.cross(p);
      for (int b = 0; b < c; ++b) vel += J.col(b) * qd[a0 + b];
      Vector3<double> acc, pv;
      Matrix3<double> jv;
      for (int r = 0; r < 3; ++r) {
        acc[r] = vel[r].v[0];  // bias acceleration (qdd = 0): d/dt (Jv(q) qd)
        pv[r] = p[r].a;
        for (int b = 0; b < 3; ++b) jv(r, b) = J(r, b).a;
      }
      internal::AccumulatePointMass(mw, pv, jv, c, true, &ws->segs[i]);
      ws->force[i].head<3>() += mw * acc;
      ws->force[i].tail<3>() += mw * pv.cross(acc);
      for (int b = 0; b < c; ++b) ws->own_bias[i][b] += mw * jv.col(b).dot(acc);
    }
    for (int b = 0; b < c; ++b) {
      v_frame += kin.twist.block<3, 1>(0, a0 + b) * qd[a0 + b];
      w_frame += kin.twist.block<3, 1>(3, a0 + b) * qd[a0 + b];
    }
  }
  ws->kin.twist.resize(6, nq);
  for (int a = 0; a < nq; ++a) {
    for (int r = 0; r < 6; ++r) ws->kin.twist(r, a) = kin.twist(r, a).a;
  }
  // C qd_a = xi_a . (sum of bias forces beyond a's segment) + own-segment part.
  cqd->setZero(nq);
  Vector6<double> beyond = Vector6<double>::Zero();
  for (int j = n - 1; j >= 0; --j) {
    const int a0 = model.offset(j);
    for (int k = 0; k < model.dofs(j); ++k) {
      (*cqd)[a0 + k] = ws->own_bias[j][k] + ws->kin.twist.col(a0 + k).dot(beyond);
    }
    beyond += ws->force[j];
  }
}

}  // namespace

template void CalcMassMatrix<double, double>(const Model&, const VectorX<double>&,
                                             MatrixX<double>*);
template void CalcGravityForces<double, double>(const Model&, const VectorX<double>&,
                                                VectorX<double>*);
template void CalcActuationMatrix<double, double>(const Model&, const VectorX<double>&,
                                                  MatrixX<double>*);
template double CalcPotentialEnergy<double, double>(const Model&, const VectorX<double>&);
template void CalcElasticForces<double, double>(const Model&, const VectorX<double>&,
                                                VectorX<double>*);
template void CalcElasticForces<Jet1, double>(const Model&, const VectorX<Jet1>&,
                                              VectorX<Jet1>*);
template void CalcMassMatrix<Jet1, double>(const Model&, const VectorX<Jet1>&, MatrixX<Jet1>*);
template void CalcGravityForces<Jet1, double>(const Model&, const VectorX<Jet1>&,
                                              VectorX<Jet1>*);
template void CalcActuationMatrix<Jet1, double>(const Model&, const VectorX<Jet1>&,
                                                MatrixX<Jet1>*);
template Jet1 CalcPotentialEnergy<Jet1, double>(const Model&, const VectorX<Jet1>&);

DynamicsWorkspace::DynamicsWorkspace() = default;
DynamicsWorkspace::~DynamicsWorkspace() = default;

void CalcGravityForces(const Model& model, const Eigen::VectorXd& q, DynamicsWorkspace* ws,
                       Eigen::VectorXd* G) {
  internal::CalcMassMoments(model, q, &ws->kin, &ws->segs, &ws->comp);
  internal::AssembleGravity(model, ws->kin.twist, ws->segs, ws->comp, G);
}

void CalcActuationMatrix(const Model& model, const Eigen::VectorXd& q, DynamicsWorkspace* ws,
                         Eigen::MatrixXd* A) {
  (void)ws;  // A needs only segment-local poses, computed on the stack.
  CalcActuationMatrix(model, q, A);
}

void CalcDynamicsTerms(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       DynamicsTerms* terms) {
  DynamicsWorkspace ws;
  CalcDynamicsTerms(model, q, qd, &ws, terms);
}

void CalcDynamicsTerms(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       DynamicsWorkspace* ws, DynamicsTerms* terms) {
  CHECK_EQ(qd.size(), model.nq()) << "qd: expected " << model.nq() << ", got " << qd.size();
  SeedAlong(q, qd, &ws->qj);
  CalcKinematics(model, ws->qj, &ws->kinj);
  CalcPointTerms(model, ws->qj, qd, ws->kinj, ws, &terms->Cqd);
  internal::CompositeBeyond(ws->segs, &ws->comp);
  internal::AssembleMassMatrix(model, ws->kin.twist, ws->segs, ws->comp, &terms->B);
  internal::AssembleGravity(model, ws->kin.twist, ws->segs, ws->comp, &terms->G);
  CalcActuationMatrix(model, q, &terms->A);
}

Eigen::VectorXd CalcCoriolisForces(const Model& model, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& qd) {
  CHECK_EQ(qd.size(), model.nq()) << "qd: expected " << model.nq() << ", got " << qd.size();
  DynamicsWorkspace ws;
  SeedAlong(q, qd, &ws.qj);
  CalcKinematics(model, ws.qj, &ws.kinj);
  Eigen::VectorXd cqd;
  CalcPointTerms(model, ws.qj, qd, ws.kinj, &ws, &cqd);
  return cqd;
}

Eigen::MatrixXd CalcCoriolisMatrix(const Model& model, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& qd) {
  const int nq = model.nq();
  VectorX<Jet1> qj;
  SeedAlong(q, qd, &qj);
  KinematicsTpl<Jet1> kin;
  CalcKinematics(model, qj, &kin);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(nq, nq);
  Matrix3X<Jet1> jv;
  for (int i = 0; i < model.num_segments(); ++i) {
    for (size_t k = 0; k < model.quad_nodes.size(); ++k) {
      const double mw = model.segments[i].mass * model.quad_weights[k];
      CalcBodyPoint(model, qj, kin, i, Jet1(model.quad_nodes[k]), &jv);
      Eigen::MatrixXd j(3, nq), jdot(3, nq);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < nq; ++c) {
          j(r, c) = jv(r, c).a;
          jdot(r, c) = jv(r, c).v[0];
        }
      }
      C += mw * j.transpose() * jdot;
    }
  }
  return C;
}

double CalcKineticEnergy(const Model& model, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& qd) {
  Eigen::MatrixXd B;
  CalcMassMatrix(model, q, &B);
  return 0.5 * qd.dot(B * qd);
}

Eigen::VectorXd CalcForwardDynamics(const Model& model, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& qd, const Eigen::VectorXd& u,
                                    const Eigen::VectorXd& tau_ext) {
  CHECK_EQ(u.size(), model.nu()) << "u: expected " << model.nu() << ", got " << u.size();
  CHECK_EQ(tau_ext.size(), model.nq())
      << "tau_ext: expected " << model.nq() << ", got " << tau_ext.size();
  DynamicsTerms t;
  CalcDynamicsTerms(model, q, qd, &t);
  Eigen::VectorXd elastic;
  CalcElasticForces(model, q, &elastic);
  const Eigen::VectorXd rhs = t.A * u + tau_ext - t.Cqd - elastic - model.damping * qd - t.G;
  return t.B.llt().solve(rhs);
}

int ChooseQuadrature(Model* model, double max_angle, double rel_tol) {
  const int n = model->num_segments();
  const int nq = model->nq();
  // Probe configurations: every segment bent by up to max_angle, in varied directions.
  std::vector<Eigen::VectorXd> probes;
  for (double frac : {0.3, 1.0}) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
    for (int i = 0; i < n; ++i) {
      const double phi = 0.7 * i + 0.3;
      const double d = model->segments[i].radius;
      q[model->offset(i)] = frac * max_angle * d * std::cos(phi);
      q[model->offset(i) + 1] = frac * max_angle * d * std::sin(phi);
    }
    probes.push_back(q);
  }
  auto eval = [&](int points, const Eigen::VectorXd& q, Eigen::MatrixXd* B, Eigen::VectorXd* G) {
    GaussLegendre01(points, &model->quad_nodes, &model->quad_weights);
    CalcMassMatrix(*model, q, B);
    CalcGravityForces(*model, q, G);
  };
  constexpr int kMaxPoints = 40;
  for (int points = 2; points < kMaxPoints; ++points) {
    bool converged = true;
    for (const auto& q : probes) {
      Eigen::MatrixXd b0, b1;
      Eigen::VectorXd g0, g1;
      eval(points, q, &b0, &g0);
      eval(points + 1, q, &b1, &g1);
      const double eb = (b1 - b0).lpNorm<Eigen::Infinity>() / b1.lpNorm<Eigen::Infinity>();
      const double gscale = std::max(g1.lpNorm<Eigen::Infinity>(), 1e-300);
      const double eg = (g1 - g0).lpNorm<Eigen::Infinity>() / gscale;
      if (eb > rel_tol || (g1.lpNorm<Eigen::Infinity>() > 0 && eg > rel_tol)) converged = false;
    }
    if (converged) {
      GaussLegendre01(points, &model->quad_nodes, &model->quad_weights);
      return points;
    }
  }
  LOG(WARNING) << "ChooseQuadrature: no convergence to " << rel_tol << " with " << kMaxPoints
               << " points; using " << kMaxPoints;
  GaussLegendre01(kMaxPoints, &model->quad_nodes, &model->quad_weights);
  return kMaxPoints;
}

}  // namespace softdob
