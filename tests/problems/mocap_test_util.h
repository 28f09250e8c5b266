#ifndef SOFTDOB_TESTS_PROBLEMS_MOCAP_TEST_UTIL_H_
#define SOFTDOB_TESTS_PROBLEMS_MOCAP_TEST_UTIL_H_

// Motion capture made from known q (the model's forward kinematics), for the tests and the
// benchmark of mocap_import.h: the rigid bodies' world poses X_WBk = X_WS0 X_S0Sk(q) X_SkBk.

#include <cmath>
#include <random>
#include <vector>

#include "problems/kinematics.h"
#include "problems/mocap_import.h"

namespace softdob::testing {

inline RigidPose Pose(const Eigen::Vector3d& axis_angle, const Eigen::Vector3d& p) {
  RigidPose X;
  if (axis_angle.norm() > 0) {
    X.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()));
  }
  X.position = p;
  return X;
}

// A Y-up world: S_0's z along world +y, the base 0.5 m, 1 m, -0.2 m from the origin.
inline RigidPose YUpBase() {
  return Pose(Eigen::Vector3d(-M_PI / 2, 0, 0), Eigen::Vector3d(0.5, 1.0, -0.2));
}

// Recording of q.row(k) at t[k]; body_offsets (n + 1, X_SkBk; empty: identity) place the
// rigid bodies off the segment frames, as a lab's would be.
inline FrameRecording RecordingFromQ(const Model& model, const std::vector<double>& t,
                                     const Eigen::MatrixXd& q, const RigidPose& X_WS0,
                                     const std::vector<RigidPose>& body_offsets = {}) {
  const int n = model.num_segments();
  FrameRecording r;
  r.path = "memory";
  r.format = "motive";
  r.body_names.push_back("base");
  for (int k = 1; k <= n; ++k) r.body_names.push_back("seg" + std::to_string(k));
  Kinematics kin;
  for (size_t s = 0; s < t.size(); ++s) {
    CalcKinematics(model, Eigen::VectorXd(q.row(s).transpose()), &kin);
    std::vector<RigidPose> poses(n + 1);
    for (int k = 0; k <= n; ++k) {
      RigidPose X_S0Sk{Eigen::Quaterniond(kin.R[k]), kin.o[k]};
      poses[k] = Compose(X_WS0, X_S0Sk);
      if (!body_offsets.empty()) poses[k] = Compose(poses[k], body_offsets[k]);
    }
    r.t.push_back(t[s]);
    r.lines.push_back(static_cast<int>(s) + 8);
    r.poses.push_back(poses);
    r.missing.emplace_back(n + 1, 0);
    r.interpolated.push_back(0);
  }
  return r;
}

// A smooth trajectory: segment i bends with amplitude `amplitude` [m] at 0.5 Hz, phases
// spread over segments and axes; dL (with elongation) 5 mm at 0.3 Hz.
inline Eigen::MatrixXd SmoothQ(const Model& model, const std::vector<double>& t,
                               double amplitude = 0.02) {
  Eigen::MatrixXd q(t.size(), model.nq());
  for (size_t s = 0; s < t.size(); ++s) {
    for (int i = 0; i < model.num_segments(); ++i) {
      const int a = model.offset(i);
      q(s, a) = amplitude * std::sin(M_PI * t[s] + 0.7 * i);
      q(s, a + 1) = amplitude * std::cos(M_PI * t[s] + 1.3 * i);
      if (model.dofs(i) == 3) q(s, a + 2) = 0.005 * std::sin(0.6 * M_PI * t[s] + i);
    }
  }
  return q;
}

inline std::vector<double> Times(int count, double rate) {
  std::vector<double> t(count);
  for (int k = 0; k < count; ++k) t[k] = k / rate;
  return t;
}

inline RigidBodyMap MapFor(const FrameRecording& r) {
  return {r.body_names[0], std::vector<std::string>(r.body_names.begin() + 1, r.body_names.end())};
}

}  // namespace softdob::testing

#endif  // SOFTDOB_TESTS_PROBLEMS_MOCAP_TEST_UTIL_H_
