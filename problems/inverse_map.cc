#include "problems/inverse_map.h"

#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>
#include <glog/logging.h>

#include <cmath>

#include "problems/pcc_segment.h"

namespace softdob {
namespace {

struct FrameResidual {
  Eigen::Matrix3d R_meas;
  Eigen::Vector3d t_meas;
  double rest_length, radius;
  bool elongation;

  template <typename T>
  bool operator()(const T* const c, T* r) const {
    SegmentPose<T> pose;
    const T length = T(rest_length) + (elongation ? c[2] : T(0));
    CalcSegmentPose<T>(c[0], c[1], length, T(radius), T(1), false, &pose);
    for (int i = 0; i < 3; ++i) r[i] = (pose.t[i] - t_meas[i]) / rest_length;
    const double w = std::sqrt(0.5);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[3 + 3 * i + j] = w * (pose.R(i, j) - R_meas(i, j));
    return true;
  }
};

// FrameResidual on the first kParams coordinates (2: dx, dy; without elongation the
// length coordinate is unused), for ceres::TinySolver's fixed-size parameter vector.
template <int kParams>
struct TinyFrameResidual {
  FrameResidual f;
  template <typename T>
  bool operator()(const T* const c, T* r) const {
    const T full[3] = {c[0], c[1], kParams == 3 ? c[kParams - 1] : T(0)};
    return f(full, r);
  }
};

template <int kParams>
void RefineTiny(const FrameResidual& f, double* c) {
  using Function = ceres::TinySolverAutoDiffFunction<TinyFrameResidual<kParams>, 12, kParams>;
  const TinyFrameResidual<kParams> residual{f};
  Function function(residual);
  ceres::TinySolver<Function> solver;
  // The tolerances of the kProblem path (no early stop on a small but nonzero cost).
  solver.options.max_num_iterations = 50;
  solver.options.gradient_tolerance = 1e-18;
  solver.options.parameter_tolerance = 1e-16;
  solver.options.cost_threshold = 0.0;
  solver.options.function_tolerance = 0.0;  // TinySolver's is absolute (default 1e-6)
  Eigen::Matrix<double, kParams, 1> x = Eigen::Map<Eigen::Matrix<double, kParams, 1>>(c);
  solver.Solve(function, &x);
  for (int i = 0; i < kParams; ++i) c[i] = x[i];
}

}  // namespace

SegmentCoordinates InvertSegmentFrame(const Segment& seg, const Eigen::Matrix3d& R,
                                      const Eigen::Vector3d& t, bool refine,
                                      RefineSolver solver) {
  SegmentCoordinates out;
  // Use both the third row and (minus) the third column: they carry the same bending in
  // the exact model, and averaging halves the effect of noise.
  const double sx = 0.5 * (R(2, 0) - R(0, 2));
  const double sy = 0.5 * (R(2, 1) - R(1, 2));
  const double theta = std::atan2(std::hypot(sx, sy), R(2, 2));
  const double phi = std::atan2(sy, sx);
  const double a = theta * std::cos(phi), b = theta * std::sin(phi);
  out.q[0] = seg.radius * a;
  out.q[1] = seg.radius * b;
  if (seg.elongation) {
    double alpha, beta, da, db;
    CalcBendingFunctions(a * a + b * b, &alpha, &beta, &da, &db);
    const Eigen::Vector3d m(-beta * a, -beta * b, alpha);
    out.q[2] = t.dot(m) / m.squaredNorm() - seg.rest_length;
  }
  FrameResidual f{R, t, seg.rest_length, seg.radius, seg.elongation};
  double c[3] = {out.q[0], out.q[1], out.q[2]};
  double r[12];
  if (refine && solver == RefineSolver::kTiny) {
    if (seg.elongation) RefineTiny<3>(f, c);
    else RefineTiny<2>(f, c);
    out.q = Eigen::Vector3d(c[0], c[1], c[2]);
  } else if (refine) {
    ceres::Problem problem;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FrameResidual, 12, 3>(
                                 new FrameResidual(f)),
                             nullptr, c);
    if (!seg.elongation) problem.SetManifold(c, new ceres::SubsetManifold(3, {2}));
    ceres::Solver::Options options;
    options.max_num_iterations = 50;
    options.logging_type = ceres::SILENT;  // a stalled step near straight is not an error
    options.function_tolerance = 1e-18;
    options.parameter_tolerance = 1e-16;
    options.gradient_tolerance = 1e-18;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out.q = Eigen::Vector3d(c[0], c[1], c[2]);
  }
  f(c, r);
  out.residual = 0;
  for (double v : r) out.residual += 0.5 * v * v;
  return out;
}

Eigen::VectorXd InvertFrames(const Model& model, const std::vector<Eigen::Matrix3d>& R,
                             const std::vector<Eigen::Vector3d>& o,
                             std::vector<double>* residuals, bool refine,
                             RefineSolver solver) {
  const int n = model.num_segments();
  CHECK_EQ(static_cast<int>(R.size()), n + 1) << "frames: expected " << n + 1 << ", got " << R.size();
  CHECK_EQ(static_cast<int>(o.size()), n + 1) << "origins: expected " << n + 1 << ", got " << o.size();
  Eigen::VectorXd q(model.nq());
  if (residuals) residuals->assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    // Relative pose of S_{i+1} in S_i; re-orthonormalise the base orientation first.
    const Eigen::Matrix3d Ri = Eigen::Quaterniond(R[i]).normalized().toRotationMatrix();
    const Eigen::Matrix3d R_rel = Ri.transpose() * R[i + 1];
    const Eigen::Vector3d t_rel = Ri.transpose() * (o[i + 1] - o[i]);
    const SegmentCoordinates c = InvertSegmentFrame(model.segments[i], R_rel, t_rel, refine, solver);
    q.segment(model.offset(i), model.dofs(i)) = c.q.head(model.dofs(i));
    if (residuals) (*residuals)[i] = c.residual;
  }
  return q;
}

}  // namespace softdob
