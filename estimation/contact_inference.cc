#include "estimation/contact_inference.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <limits>
#include <cmath>
#include <numeric>

#include "estimation/contact_detector.h"  // ChiSquareSurvival
#include "problems/kinematics.h"

namespace softdob {
namespace {

// The weighted least-squares force of the force model at body points of one posture.
class PointSolver {
 public:
  PointSolver(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
              const Eigen::MatrixXd& cov, const ContactInferenceOptions& options)
      : model_(model), q_(q), options_(options) {
    const int nq = model.nq();
    CHECK_EQ(q.size(), nq) << "q: expected " << nq << ", got " << q.size();
    CHECK_EQ(tau.size(), nq) << "tau: expected " << nq << ", got " << tau.size();
    CHECK(cov.rows() == nq && cov.cols() == nq) << "cov: expected " << nq << "x" << nq;
    llt_.compute(cov);
    CHECK(llt_.info() == Eigen::Success) << "contact inference: covariance not positive definite";
    l_inv_ = llt_.matrixL().solve(Eigen::MatrixXd::Identity(nq, nq));
    b_ = llt_.matrixL().solve(tau);
    jr_.resize(nq, 3);
    a_.resize(nq, 3);
    res_.resize(nq);
    d2_ = b_.squaredNorm();
    inflation_ = 1.0 + options.model_error * options.model_error * d2_ / nq;
    CalcKinematics(model, q, &kin_);
  }

  // The fit at (segment, s) with the inflation c (1: untempered). The normal equations of
  // the whitened 3-column problem A = L^-1 Jc^T R (fixed-size solves, no allocation).
  PointFit Fit(int segment, double s, double c) {
    const Eigen::Vector3d p = CalcBodyPoint(model_, q_, kin_, segment, s, &jv_, nullptr, &r_);
    jr_.noalias() = jv_.transpose() * r_;  // nq x 3: the columns of n1, n2, t
    a_.noalias() = l_inv_.triangularView<Eigen::Lower>() * jr_;
    const Eigen::Matrix3d g = a_.transpose() * a_;
    const Eigen::Vector3d h = a_.transpose() * b_;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    double penalty = 0.0;
    if (options_.free_force) {
      x = g.completeOrthogonalDecomposition().solve(h);
    } else {
      const Eigen::Matrix2d g2 = g.topLeftCorner<2, 2>();
      x.head<2>() = g2.completeOrthogonalDecomposition().solve(h.head<2>());
      const double sigma_t = options_.friction * x.head<2>().norm();
      if (sigma_t > 0.0) {
        // min ||A x - b||^2 / c + (x3 / sigma_t)^2: (G + diag(0, 0, c / sigma_t^2)) x = A^T b.
        Eigen::Matrix3d gp = g;
        gp(2, 2) += c / (sigma_t * sigma_t);
        x = gp.completeOrthogonalDecomposition().solve(h);
        penalty = (x[2] / sigma_t) * (x[2] / sigma_t);
      }
    }
    res_.noalias() = a_ * x;
    res_ -= b_;
    PointFit f;
    f.chi2 = res_.squaredNorm();
    f.cost = f.chi2 / c + penalty;
    f.d2 = d2_;
    f.force = r_ * x;
    point_ = p;
    return f;
  }

  double inflation() const { return inflation_; }
  double d2() const { return d2_; }
  const Eigen::Vector3d& last_point() const { return point_; }
  const Eigen::Matrix3Xd& last_jv() const { return jv_; }

 private:
  const Model& model_;
  const Eigen::VectorXd& q_;
  const ContactInferenceOptions& options_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd b_;
  double d2_ = 0.0, inflation_ = 1.0;
  Kinematics kin_;
  Eigen::Matrix3Xd jv_;
  Eigen::Matrix3d r_;
  Eigen::MatrixXd l_inv_;                // L^-1 (lower)
  Eigen::Matrix<double, Eigen::Dynamic, 3> jr_, a_;
  Eigen::VectorXd res_;
  Eigen::Vector3d point_;
};

// Golden-section search of J(s) over [lo, hi] on one segment; returns s.
double RefineS(PointSolver* solver, int segment, double lo, double hi, double c) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = solver->Fit(segment, x1, c).cost, f2 = solver->Fit(segment, x2, c).cost;
  for (int it = 0; it < 40 && hi - lo > 1e-7; ++it) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = solver->Fit(segment, x1, c).cost;
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = solver->Fit(segment, x2, c).cost;
    }
  }
  return f1 <= f2 ? x1 : x2;
}

// Marks the highest-posterior cells up to `level` and collects the set's intervals,
// segments and force range.
void CredibleSet(int cells_per_segment, ContactInference* out) {
  std::vector<int> order(out->cells.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return out->cells[a].posterior > out->cells[b].posterior;
  });
  double mass = 0.0;
  for (int i : order) {
    if (mass >= out->level) break;
    out->cells[i].in_set = true;
    mass += out->cells[i].posterior;
  }
  const double w = 1.0 / cells_per_segment;
  std::vector<bool> touched;
  out->force_lo = std::numeric_limits<double>::infinity();
  out->force_hi = 0.0;
  for (size_t i = 0; i < out->cells.size(); ++i) {
    const PosteriorCell& c = out->cells[i];
    if (!c.in_set) continue;
    const int k = static_cast<int>(i) % cells_per_segment;
    const double lo = c.segment + k * w, hi = c.segment + (k + 1) * w;
    if (!out->credible.empty() && std::abs(out->credible.back().hi - lo) < 1e-12) {
      out->credible.back().hi = hi;
      out->credible.back().mass += c.posterior;
    } else {
      out->credible.push_back({lo, hi, c.posterior});
    }
    out->set_width += w;
    if (static_cast<int>(touched.size()) <= c.segment) touched.resize(c.segment + 1, false);
    touched[c.segment] = true;
    out->force_lo = std::min(out->force_lo, c.force.norm());
    out->force_hi = std::max(out->force_hi, c.force.norm());
  }
  for (size_t seg = 0; seg < touched.size(); ++seg) {
    if (!touched[seg]) continue;
    ++out->set_segments;
    out->set_segment = out->set_segments == 1 ? static_cast<int>(seg) : -1;
  }
}

// The arc point that splits the posterior mass in half (linear within its cell), as a
// segment and fraction; the first segment's base is kept at its first cell's centre.
void PosteriorMedian(const std::vector<PosteriorCell>& cells, int cells_per_segment, int* segment,
                     double* s) {
  const double w = 1.0 / cells_per_segment;
  double mass = 0.0, arc = 0.0;
  for (size_t i = 0; i < cells.size(); ++i) {
    const double lo = cells[i].segment + (static_cast<int>(i) % cells_per_segment) * w;
    arc = lo + w;
    if (mass + cells[i].posterior >= 0.5 && cells[i].posterior > 0.0) {
      arc = lo + (0.5 - mass) / cells[i].posterior * w;
      break;
    }
    mass += cells[i].posterior;
  }
  const int n = cells.back().segment + 1;
  *segment = std::clamp(static_cast<int>(std::floor(arc)), 0, n - 1);
  *s = std::clamp(arc - *segment, *segment == 0 ? 0.5 * w : 0.0, 1.0);
}

}  // namespace

bool ContactInferenceOptions::IsValid(std::string* error) const {
  if (cells < 4 || cells > 10000) {
    *error = "cells: must be in [4, 10000], got " + std::to_string(cells);
    return false;
  }
  if (!(level > 0.0 && level < 1.0)) {
    *error = "level: must be in (0, 1)";
    return false;
  }
  if (!(friction >= 0.0) || !std::isfinite(friction)) {
    *error = "friction: must be finite and >= 0";
    return false;
  }
  if (!(model_error >= 0.0) || !std::isfinite(model_error)) {
    *error = "model_error: must be finite and >= 0";
    return false;
  }
  if (!(max_width > 0.0) || !std::isfinite(max_width)) {
    *error = "max_width: must be finite and > 0";
    return false;
  }
  if (!(max_force_spread >= 1.0)) {
    *error = "max_force_spread: must be >= 1";
    return false;
  }
  return true;
}

bool ContactInference::InSet(double arc) const {
  for (const ArcInterval& i : credible) {
    if (arc >= i.lo - 1e-12 && arc <= i.hi + 1e-12) return true;
  }
  return false;
}

PointFit FitAtPoint(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                    const Eigen::MatrixXd& cov, int segment, double s,
                    const ContactInferenceOptions& options) {
  CHECK(segment >= 0 && segment < model.num_segments()) << "segment " << segment;
  PointSolver solver(model, q, tau, cov, options);
  return solver.Fit(segment, std::clamp(s, 0.0, 1.0), 1.0);
}

ContactInference InferContact(const Model& model, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& tau, const Eigen::MatrixXd& cov,
                              const ContactInferenceOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << "contact inference options: " << error;
  CHECK(ValidateModel(model).empty()) << ValidateModel(model);
  PointSolver solver(model, q, tau, cov, options);
  const double c = solver.inflation();
  const int n = model.num_segments(), m = options.cells;
  ContactInference out;
  out.level = options.level;
  out.inflation = c;
  out.cells.resize(static_cast<size_t>(n) * m);
  double j_min = std::numeric_limits<double>::infinity();
  int i_min = 0;
  for (int seg = 0; seg < n; ++seg) {
    for (int k = 0; k < m; ++k) {
      PosteriorCell& cell = out.cells[seg * m + k];
      cell.segment = seg;
      cell.s = (k + 0.5) / m;
      const PointFit f = solver.Fit(seg, cell.s, c);
      cell.chi2 = f.chi2;
      cell.cost = f.cost;
      cell.force = f.force;
      if (f.cost < j_min) {
        j_min = f.cost;
        i_min = seg * m + k;
      }
    }
  }
  double total = 0.0;
  for (PosteriorCell& cell : out.cells) total += (cell.posterior = std::exp(-0.5 * (cell.cost - j_min)));
  for (PosteriorCell& cell : out.cells) cell.posterior /= total;
  CredibleSet(m, &out);
  // The best cell refined over itself and its neighbours on its segment (never below the
  // first cell's centre on the first segment, whose base does not move: there the lever
  // vanishes and the force grows without bound).
  const PosteriorCell& top = out.cells[i_min];
  const double s_floor = top.segment == 0 ? 0.5 / m : 0.0;
  const double s_ref = RefineS(&solver, top.segment, std::max(s_floor, top.s - 1.0 / m),
                               std::min(1.0, top.s + 1.0 / m), c);
  const bool refined = solver.Fit(top.segment, s_ref, c).cost < top.cost;
  int seg_best = top.segment;
  double s_best = refined ? s_ref : top.s;
  if (out.set_segments > 1) out.flags |= kAmbiguityMultiSegment;
  if (out.set_width > options.max_width + 1e-12) out.flags |= kAmbiguityWide;
  if (!(out.force_hi <= options.max_force_spread * out.force_lo)) out.flags |= kAmbiguityForceSpread;
  if (out.ambiguous()) {
    // The maximum of a flat posterior is arbitrary: report its median along the body.
    out.median_point = true;
    PosteriorMedian(out.cells, m, &seg_best, &s_best);
  }
  const PointFit best = solver.Fit(seg_best, s_best, c);
  out.best.segment = seg_best;
  out.best.s = s_best;
  out.best.force = best.force;
  out.best.point = solver.last_point();
  out.best.chi2 = best.chi2;
  out.best.residual_norm = (solver.last_jv().transpose() * best.force - tau).norm();
  out.dof = model.nq() - (options.free_force ? 3 : 2) - 1;
  out.p_value = out.dof >= 1 ? ChiSquareSurvival(best.chi2 / c, out.dof) : 1.0;
  return out;
}

Localisation AsLocalisation(const ContactInference& inf, double min_separation) {
  Localisation L;
  L.best = inf.best;
  L.ambiguous = inf.ambiguous();
  std::vector<const PosteriorCell*> best_of(inf.best.segment + 1, nullptr);
  for (const PosteriorCell& c : inf.cells) {
    if (static_cast<int>(best_of.size()) <= c.segment) best_of.resize(c.segment + 1, nullptr);
    if (!best_of[c.segment] || c.cost < best_of[c.segment]->cost) best_of[c.segment] = &c;
  }
  for (const PosteriorCell* c : best_of) {
    if (!c) continue;
    ContactCandidate k;
    k.segment = c->segment;
    k.s = c->s;
    k.force = c->force;
    k.chi2 = c->chi2;
    L.candidates.push_back(k);
  }
  std::sort(L.candidates.begin(), L.candidates.end(),
            [](const ContactCandidate& x, const ContactCandidate& y) { return x.chi2 < y.chi2; });
  L.runner_up.segment = -1;
  L.runner_up.chi2 = std::numeric_limits<double>::infinity();
  for (const ContactCandidate& c : L.candidates) {
    if (std::abs(c.arc() - L.best.arc()) > min_separation) {
      L.runner_up = c;
      break;
    }
  }
  return L;
}

ContactModelErrorCalibration CalibrateContactModelError(const Model& model,
                                                        const std::vector<KnownContact>& contacts,
                                                        const ContactInferenceOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << "contact inference options: " << error;
  const int nq = model.nq();
  ContactModelErrorCalibration out;
  out.contacts = static_cast<int>(contacts.size());
  out.dof = nq - (options.free_force ? 3 : 2);
  if (contacts.empty() || out.dof < 1) return out;
  std::vector<double> chi2, d2;
  for (const KnownContact& k : contacts) {
    const PointFit f = FitAtPoint(model, k.q, k.tau, k.cov, k.segment, k.s, options);
    chi2.push_back(f.chi2);
    d2.push_back(f.d2);
  }
  auto mean_at = [&](double kappa) {
    double sum = 0.0;
    for (size_t i = 0; i < chi2.size(); ++i) sum += chi2[i] / (1.0 + kappa * kappa * d2[i] / nq);
    return sum / static_cast<double>(chi2.size());
  };
  out.mean_chi2 = mean_at(0.0);
  out.mean_inflated = out.mean_chi2;
  if (out.mean_chi2 <= out.dof) return out;
  double lo = std::log(1e-8), hi = std::log(1e3);  // log kappa
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mean_at(std::exp(mid)) > out.dof ? lo : hi) = mid;
  }
  out.kappa = std::exp(hi);
  out.mean_inflated = mean_at(out.kappa);
  return out;
}

}  // namespace softdob
