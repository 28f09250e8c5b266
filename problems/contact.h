#ifndef SOFTDOB_PROBLEMS_CONTACT_H_
#define SOFTDOB_PROBLEMS_CONTACT_H_

// External loads on the robot body for the simulator: Cartesian point forces and penalty
// contacts. Every load produces a Cartesian force f at a body point (segment, s) in S_0;
// the simulator maps it to tau_ext = Jv(q; segment, s)^T f and logs both.
//
// Penalty contacts treat the body as a tube of radius `body_radius` around the PCC
// backbone, sampled at `probes_per_segment` points per segment. A probe that penetrates
// an obstacle by depth delta > 0 receives the normal force
//     f = (stiffness delta + damping d(delta)/dt)_+ n
// (never pulling), n the obstacle's outward normal at the probe.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "problems/eigen_types.h"
#include "problems/kinematics.h"
#include "problems/robot_model.h"

namespace softdob {

// A force applied at one body point.
struct BodyForce {
  int segment = 0;  // 0-based
  double s = 1.0;   // fraction along the segment
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N], in S_0
};

// A prescribed force at a fixed body point, a function of time (e.g. a step).
struct PointLoad {
  int segment = 0;
  double s = 0.5;
  std::function<Eigen::Vector3d(double t)> force;  // [N], S_0
};

// An obstacle for penalty contact.
class Obstacle {
 public:
  virtual ~Obstacle() = default;
  // Signed distance [m] from point p (S_0) to the obstacle surface at time t (negative
  // inside), its outward unit normal, and the surface velocity along the normal [m/s].
  virtual double SignedDistance(double t, const Eigen::Vector3d& p, Eigen::Vector3d* normal,
                                double* normal_velocity) const = 0;
  virtual std::string Describe() const = 0;
};

// Half-space {x : n . x <= offset} is solid (a floor or a wall).
std::shared_ptr<Obstacle> MakePlane(const Eigen::Vector3d& normal, double offset);
// An edge: the line through `point` along `direction`, with a rounding radius (a table edge).
std::shared_ptr<Obstacle> MakeEdge(const Eigen::Vector3d& point, const Eigen::Vector3d& direction,
                                   double radius);
// A cylinder (a pole) of `radius` along `direction`, whose axis passes through center(t).
std::shared_ptr<Obstacle> MakeMovingCylinder(std::function<Eigen::Vector3d(double t)> center,
                                             const Eigen::Vector3d& direction, double radius);

struct PenaltyContact {
  std::shared_ptr<Obstacle> obstacle;
  double stiffness = 200.0;  // [N/m]
  double damping = 2.0;      // [N s/m]
  double body_radius = 0.02; // [m], tube radius of the robot body
  int probes_per_segment = 11;
};

// Forces of all penalty contacts at (t, q, qd), appended to `forces`.
void CalcContactForces(double t, const Model& model, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& qd, const Kinematics& kin,
                       const std::vector<PenaltyContact>& contacts,
                       std::vector<BodyForce>* forces);

// tau_ext = sum Jv^T f over `forces` (nq).
Eigen::VectorXd CalcGeneralizedForce(const Model& model, const Eigen::VectorXd& q,
                                     const Kinematics& kin, const std::vector<BodyForce>& forces);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_CONTACT_H_
