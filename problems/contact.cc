#include "problems/contact.h"

#include <glog/logging.h>

#include <sstream>

namespace softdob {
namespace {

class Plane : public Obstacle {
 public:
  Plane(const Eigen::Vector3d& n, double offset) : n_(n.normalized()), offset_(offset) {}
  double SignedDistance(double, const Eigen::Vector3d& p, Eigen::Vector3d* normal,
                        double* normal_velocity) const override {
    *normal = n_;
    *normal_velocity = 0.0;
    return n_.dot(p) - offset_;
  }
  std::string Describe() const override {
    std::ostringstream os;
    os << "plane n=[" << n_.transpose() << "] offset=" << offset_;
    return os.str();
  }

 private:
  Eigen::Vector3d n_;
  double offset_;
};

// Distance to a line (axis through c along e) minus a radius; shared by edge and pole.
double LineDistance(const Eigen::Vector3d& c, const Eigen::Vector3d& e, double radius,
                    const Eigen::Vector3d& p, Eigen::Vector3d* normal) {
  Eigen::Vector3d r = (p - c) - (p - c).dot(e) * e;
  const double dist = r.norm();
  if (dist > 1e-12) {
    *normal = r / dist;
  } else {
    // On the axis: any direction perpendicular to e.
    *normal = e.unitOrthogonal();
  }
  return dist - radius;
}

class Edge : public Obstacle {
 public:
  Edge(const Eigen::Vector3d& point, const Eigen::Vector3d& direction, double radius)
      : c_(point), e_(direction.normalized()), radius_(radius) {}
  double SignedDistance(double, const Eigen::Vector3d& p, Eigen::Vector3d* normal,
                        double* normal_velocity) const override {
    *normal_velocity = 0.0;
    return LineDistance(c_, e_, radius_, p, normal);
  }
  std::string Describe() const override {
    std::ostringstream os;
    os << "edge through [" << c_.transpose() << "] along [" << e_.transpose()
       << "] radius " << radius_;
    return os.str();
  }

 private:
  Eigen::Vector3d c_, e_;
  double radius_;
};

class MovingCylinder : public Obstacle {
 public:
  MovingCylinder(std::function<Eigen::Vector3d(double)> center, const Eigen::Vector3d& e,
                 double radius)
      : center_(std::move(center)), e_(e.normalized()), radius_(radius) {}
  double SignedDistance(double t, const Eigen::Vector3d& p, Eigen::Vector3d* normal,
                        double* normal_velocity) const override {
    const Eigen::Vector3d c = center_(t);
    const double d = LineDistance(c, e_, radius_, p, normal);
    // Surface velocity along the normal, central difference of the prescribed motion
    // (smooth trajectories; h small against their time scale).
    const double h = 1e-5;
    *normal_velocity = normal->dot((center_(t + h) - center_(t - h)) / (2 * h));
    return d;
  }
  std::string Describe() const override {
    std::ostringstream os;
    os << "moving cylinder along [" << e_.transpose() << "] radius " << radius_;
    return os.str();
  }

 private:
  std::function<Eigen::Vector3d(double)> center_;
  Eigen::Vector3d e_;
  double radius_;
};

}  // namespace

std::shared_ptr<Obstacle> MakePlane(const Eigen::Vector3d& normal, double offset) {
  CHECK_GT(normal.norm(), 0.0);
  return std::make_shared<Plane>(normal, offset);
}

std::shared_ptr<Obstacle> MakeEdge(const Eigen::Vector3d& point, const Eigen::Vector3d& direction,
                                   double radius) {
  CHECK_GT(direction.norm(), 0.0);
  CHECK_GE(radius, 0.0);
  return std::make_shared<Edge>(point, direction, radius);
}

std::shared_ptr<Obstacle> MakeMovingCylinder(std::function<Eigen::Vector3d(double t)> center,
                                             const Eigen::Vector3d& direction, double radius) {
  CHECK_GT(direction.norm(), 0.0);
  CHECK_GE(radius, 0.0);
  return std::make_shared<MovingCylinder>(std::move(center), direction, radius);
}

void CalcContactForces(double t, const Model& model, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& qd, const Kinematics& kin,
                       const std::vector<PenaltyContact>& contacts,
                       std::vector<BodyForce>* forces) {
  Eigen::Matrix3Xd jv;
  for (const PenaltyContact& c : contacts) {
    CHECK(c.obstacle != nullptr);
    CHECK_GE(c.probes_per_segment, 2);
    for (int i = 0; i < model.num_segments(); ++i) {
      for (int k = 0; k < c.probes_per_segment; ++k) {
        // Probe k of segment i; the base of segment i > 0 is the tip of segment i-1,
        // so skip it there to count every backbone point once.
        if (i > 0 && k == 0) continue;
        const double s = static_cast<double>(k) / (c.probes_per_segment - 1);
        const Eigen::Vector3d p = CalcBodyPoint(model, q, kin, i, s, &jv);
        Eigen::Vector3d n;
        double surface_vn = 0.0;
        const double dist = c.obstacle->SignedDistance(t, p, &n, &surface_vn);
        const double depth = c.body_radius - dist;
        if (depth <= 0) continue;
        const double depth_rate = -(n.dot(jv * qd) - surface_vn);
        const double magnitude = c.stiffness * depth + c.damping * depth_rate;
        if (magnitude <= 0) continue;
        forces->push_back({i, s, magnitude * n});
      }
    }
  }
}

Eigen::VectorXd CalcGeneralizedForce(const Model& model, const Eigen::VectorXd& q,
                                     const Kinematics& kin, const std::vector<BodyForce>& forces) {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nq());
  Eigen::Matrix3Xd jv;
  for (const BodyForce& f : forces) {
    CalcBodyPoint(model, q, kin, f.segment, f.s, &jv);
    // tau_ext = Jc^T f
    tau += jv.transpose() * f.force;
  }
  return tau;
}

}  // namespace softdob
