#ifndef SOFTDOB_PROBLEMS_INVERSE_MAP_H_
#define SOFTDOB_PROBLEMS_INVERSE_MAP_H_

// From measured frames to PCC coordinates (how motion capture becomes q, the paper's
// ref. [20]). A measured frame of S_{i+1} relative to S_i gives (dx, dy[, dL]) in closed
// form: with R as in pcc_segment.h, R(2,0) = alpha a, R(2,1) = alpha b, R(2,2) = cos(theta),
// so theta = atan2(|(R20, R21)|, R22), the bending direction is atan2(R21, R20), and
// (dx, dy) = d theta (cos, sin). The length follows from t = L [-beta a, -beta b, alpha] by
// least squares. Measurement noise makes the frame unreachable in general (PCC has no
// twist about the axis, and t must lie on the arc that R fixes): the closed form is then
// refined by a Gauss-Newton least-squares projection (Ceres) on
//     || (t(q) - t_meas) / L0 ||^2 + || R(q) - R_meas ||_F^2 / 2,
// which degrades gracefully: its error grows linearly with the noise.

#include <vector>

#include "problems/eigen_types.h"
#include "problems/robot_model.h"

namespace softdob {

struct SegmentCoordinates {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  // dx, dy [m], dL [m] (0 without elongation)
  double residual = 0.0;  // cost at the solution (0 when the frame is exactly reachable)
};

// The solver of the least-squares refinement; both minimise the same cost from the same
// start with the same tolerances. kProblem: a ceres::Problem per call (the original path;
// the twins' logs use it). kTiny: ceres::TinySolver (dense Levenberg-Marquardt on the
// stack, no Problem to build: about 10x faster, what motion-capture import uses); the two
// agree to round-off on exact frames and to 1e-10 m on noisy ones (inverse_map_test),
// except where kProblem stalls ("consecutive invalid steps") and keeps its closed-form
// start: 9 of 18673 frames of the MuJoCo soft arm's pushes run, where kTiny reaches a
// lower cost (inverse_map_test, TinySolverWhereTheProblemPathStalls).
enum class RefineSolver { kProblem, kTiny };

// R_rel, t_rel: measured pose of the segment's tip frame in its base frame.
SegmentCoordinates InvertSegmentFrame(const Segment& segment, const Eigen::Matrix3d& R_rel,
                                      const Eigen::Vector3d& t_rel, bool refine = true,
                                      RefineSolver solver = RefineSolver::kProblem);

// Measured frames S_0..S_n (orientations and origins in any common world frame) to q (nq).
// refine = false: the closed form only (exact for reachable frames; no least squares).
Eigen::VectorXd InvertFrames(const Model& model, const std::vector<Eigen::Matrix3d>& R,
                             const std::vector<Eigen::Vector3d>& o,
                             std::vector<double>* residuals = nullptr, bool refine = true,
                             RefineSolver solver = RefineSolver::kProblem);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_INVERSE_MAP_H_
