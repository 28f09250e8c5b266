#include "problems/robot_model.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <sstream>

namespace softdob {

const char* InputModelName(InputModel m) {
  return m == InputModel::kChambers ? "chambers" : "paired_torques";
}

std::string ValidateModel(const Model& model) {
  std::ostringstream err;
  if (model.segments.empty()) return "segments: expected at least 1 segment, got 0";
  for (int i = 0; i < model.num_segments(); ++i) {
    const Segment& s = model.segments[i];
    const std::string where = "segments[" + std::to_string(i) + "].";
    if (!(s.rest_length > 0) || !std::isfinite(s.rest_length))
      return where + "rest_length: must be positive and finite, got " + std::to_string(s.rest_length);
    if (!(s.radius > 0) || !std::isfinite(s.radius))
      return where + "radius: must be positive and finite, got " + std::to_string(s.radius);
    if (!(s.mass > 0) || !std::isfinite(s.mass))
      return where + "mass: must be positive and finite, got " + std::to_string(s.mass);
    if (!(s.stiffening >= 0) || !std::isfinite(s.stiffening))
      return where + "stiffening: must be non-negative, got " + std::to_string(s.stiffening);
  }
  const int nq = model.nq();
  auto check_matrix = [&](const Eigen::MatrixXd& m, const char* name, bool need_pd) -> std::string {
    if (m.rows() != nq || m.cols() != nq) {
      return std::string(name) + ": expected " + std::to_string(nq) + "x" + std::to_string(nq) +
             ", got " + std::to_string(m.rows()) + "x" + std::to_string(m.cols());
    }
    if (!m.allFinite()) return std::string(name) + ": non-finite entry";
    if ((m - m.transpose()).lpNorm<Eigen::Infinity>() > 1e-12 * (1 + m.lpNorm<Eigen::Infinity>()))
      return std::string(name) + ": must be symmetric";
    if (need_pd) {
      Eigen::LLT<Eigen::MatrixXd> llt(m);
      if (llt.info() != Eigen::Success) return std::string(name) + ": must be positive definite";
    } else {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
      if (es.eigenvalues().minCoeff() < 0) return std::string(name) + ": must be positive semi-definite";
    }
    return "";
  };
  if (std::string e = check_matrix(model.stiffness, "stiffness", false); !e.empty()) return e;
  // D may be singular for simulation (D = 0 conserves energy); observers need D > 0 and
  // check it themselves.
  if (std::string e = check_matrix(model.damping, "damping", false); !e.empty()) return e;
  if (!model.gravity.allFinite()) return "gravity: non-finite entry";
  if (model.input_model == InputModel::kChambers) {
    if (!(model.chamber_moment_slope > 0))
      return "actuation.moment_slope: must be positive for chambers";
    if (static_cast<int>(model.chamber_gain.size()) != model.nu())
      return "actuation.gains: expected " + std::to_string(model.nu()) + ", got " +
             std::to_string(model.chamber_gain.size());
  }
  if (model.quad_nodes.empty() || model.quad_nodes.size() != model.quad_weights.size())
    return "quadrature: missing (call ChooseQuadrature)";
  return "";
}

void GaussLegendre01(int points, std::vector<double>* nodes, std::vector<double>* weights) {
  CHECK_GE(points, 1);
  nodes->assign(points, 0.0);
  weights->assign(points, 0.0);
  // Newton iteration on P_n from Chebyshev-like starting points; nodes on [-1, 1] mapped
  // to [0, 1] (weights halved).
  for (int i = 0; i < (points + 1) / 2; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (points + 0.5));
    double dp = 0.0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= points; ++k) {
        const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      if (points == 1) p1 = x, p0 = 1.0;
      dp = points * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // recompute derivative at the converged node
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= points; ++k) {
      const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = pk;
    }
    dp = points * (x * p1 - p0) / (x * x - 1.0);
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    (*nodes)[i] = 0.5 * (1.0 - x);
    (*nodes)[points - 1 - i] = 0.5 * (1.0 + x);
    (*weights)[i] = 0.5 * w;
    (*weights)[points - 1 - i] = 0.5 * w;
  }
}

}  // namespace softdob
