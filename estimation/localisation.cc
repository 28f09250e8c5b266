#include "estimation/localisation.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

// The only translation unit that instantiates the kinematics for this Jet (slow to compile).
#include "problems/internal/kinematics_impl.h"
#include "estimation/contact_detector.h"  // ChiSquareQuantile, ChiSquareSurvival
#include "problems/errors.h"

namespace softdob {

using Jet4 = ceres::Jet<double, 4>;  // (s, f_x, f_y, f_z)
template void CalcKinematics<Jet4, double>(const Model&, const VectorX<Jet4>&,
                                           KinematicsTpl<Jet4>*);
template Vector3<Jet4> CalcBodyPoint<Jet4, double>(const Model&, const VectorX<Jet4>&,
                                                   const KinematicsTpl<Jet4>&, int, const Jet4&,
                                                   Matrix3X<Jet4>*, Matrix3X<Jet4>*,
                                                   Matrix3<Jet4>*);

namespace {

// The kinematics at the (constant) q, as double and as Jet4 (zero derivatives).
struct FixedPose {
  VectorX<double> q;
  Kinematics kin;
  VectorX<Jet4> q_jet;
  KinematicsTpl<Jet4> kin_jet;
};

// Residual r = L^-1 (Jc(q; segment, s)^T f) - L^-1 tau, nq values; parameters s (1), f (3).
struct ContactFitResidual {
  ContactFitResidual(const Model* model, const FixedPose* pose, const Eigen::MatrixXd* l_inv,
                     const Eigen::VectorXd* tau_white, int segment)
      : model_(model), pose_(pose), l_inv_(l_inv), tau_white_(tau_white), segment_(segment) {}

  template <typename T>
  bool operator()(const T* s, const T* f, T* residual) const {
    Matrix3X<T> jv;
    if constexpr (std::is_same_v<T, double>) {
      CalcBodyPoint(*model_, pose_->q, pose_->kin, segment_, s[0], &jv);
    } else {
      static_assert(std::is_same_v<T, Jet4>);
      CalcBodyPoint(*model_, pose_->q_jet, pose_->kin_jet, segment_, s[0], &jv);
    }
    const Vector3<T> force(f[0], f[1], f[2]);
    // tau(s, f) = Jc(s)^T f
    const VectorX<T> tau = jv.transpose() * force;
    const Eigen::Index n = tau.size();
    for (Eigen::Index a = 0; a < n; ++a) {
      T acc = T(0.0);
      for (Eigen::Index b = 0; b <= a; ++b) acc += (*l_inv_)(a, b) * tau[b];  // L^-1 lower
      residual[a] = acc - (*tau_white_)[a];
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model* model, const FixedPose* pose,
                                     const Eigen::MatrixXd* l_inv,
                                     const Eigen::VectorXd* tau_white, int segment) {
    return new ceres::AutoDiffCostFunction<ContactFitResidual, ceres::DYNAMIC, 1, 3>(
        new ContactFitResidual(model, pose, l_inv, tau_white, segment),
        static_cast<int>(tau_white->size()));
  }

  const Model* model_;
  const FixedPose* pose_;
  const Eigen::MatrixXd* l_inv_;
  const Eigen::VectorXd* tau_white_;
  int segment_;
};

// L^-1 for cov = L L^T (lower triangular); CHECKs that cov is positive definite.
Eigen::MatrixXd InverseCholeskyFactor(const Eigen::MatrixXd& cov) {
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  CHECK(llt.info() == Eigen::Success) << "localisation: covariance not positive definite";
  const Eigen::Index n = cov.rows();
  return llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n)).triangularView<Eigen::Lower>();
}

// The numerical rank of the columns of a (each scaled to unit norm, so that the units of
// s and f do not matter): singular values above 1e-9 of the largest.
int ColumnRank(Eigen::MatrixXd a) {
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    if (const double n = a.col(c).norm(); n > 0.0) a.col(c) /= n;
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
  if (sv.size() == 0 || !(sv[0] > 0.0)) return 0;
  return static_cast<int>((sv.array() > 1e-9 * sv[0]).count());
}

// The directions the fit moves Jc^T f in at candidate c (nq x 4): d(Jc^T f)/ds (autodiff
// in s) and the columns of Jc^T.
Eigen::MatrixXd FittedDirections(const Model& model, const Eigen::VectorXd& q,
                                 const ContactCandidate& c) {
  const VectorX<Jet4> q_jet = q.cast<Jet4>();
  KinematicsTpl<Jet4> kin_jet;
  CalcKinematics(model, q_jet, &kin_jet);
  Matrix3X<Jet4> jv;
  CalcBodyPoint(model, q_jet, kin_jet, c.segment, Jet4(c.s, 0), &jv);
  Eigen::MatrixXd d(q.size(), 4);
  for (Eigen::Index a = 0; a < q.size(); ++a) {
    d(a, 0) = jv(0, a).v[0] * c.force.x() + jv(1, a).v[0] * c.force.y() + jv(2, a).v[0] * c.force.z();
    for (int k = 0; k < 3; ++k) d(a, 1 + k) = jv(k, a).a;
  }
  return d;
}

}  // namespace

bool LocalisationOptions::IsValid(std::string* error) const {
  if (starts.empty()) {
    *error = "starts: at least one start fraction";
    return false;
  }
  for (double s : starts) {
    if (!(s >= 0.0 && s <= 1.0)) {
      *error = "starts: fractions must be in [0, 1], got " + std::to_string(s);
      return false;
    }
  }
  if (!(ambiguity_chi2 >= 0.0) || !std::isfinite(ambiguity_chi2)) {
    *error = "ambiguity_chi2: must be >= 0";
    return false;
  }
  if (!(min_separation >= 0.0) || !std::isfinite(min_separation)) {
    *error = "min_separation: must be >= 0";
    return false;
  }
  if (!(proximal_level >= 0.0 && proximal_level < 1.0)) {
    *error = "proximal_level: must be in [0, 1)";
    return false;
  }
  if (!(junction_chi2_scale >= 1.0) || !std::isfinite(junction_chi2_scale)) {
    *error = "junction_chi2_scale: must be >= 1";
    return false;
  }
  if (max_iterations < 1) {
    *error = "max_iterations: must be >= 1";
    return false;
  }
  return true;
}

ContactChi2Calibration CalibrateContactChi2Scale(const Model& model,
                                                 const std::vector<KnownContact>& contacts) {
  const int nq = model.nq();
  ContactChi2Calibration out;
  out.contacts = static_cast<int>(contacts.size());
  out.dof = nq - 3;
  if (contacts.empty() || out.dof < 1) return out;
  Kinematics kin;
  Eigen::Matrix3Xd jv;
  double sum = 0.0;
  for (const KnownContact& k : contacts) {
    CHECK_EQ(k.q.size(), nq) << "q: expected " << nq << ", got " << k.q.size();
    CHECK_EQ(k.tau.size(), nq) << "tau: expected " << nq << ", got " << k.tau.size();
    CHECK(k.cov.rows() == nq && k.cov.cols() == nq) << "cov: expected " << nq << "x" << nq;
    CHECK(k.segment >= 0 && k.segment < model.num_segments()) << "segment " << k.segment;
    CalcKinematics(model, k.q, &kin);
    CalcBodyPoint(model, k.q, kin, k.segment, k.s, &jv);
    Eigen::LLT<Eigen::MatrixXd> llt(k.cov);
    CHECK(llt.info() == Eigen::Success) << "calibration: covariance not positive definite";
    const Eigen::MatrixXd a = llt.matrixL().solve(Eigen::MatrixXd(jv.transpose()));
    const Eigen::VectorXd b = llt.matrixL().solve(k.tau);
    // chi2 = min_f ||L^-1 (Jc^T f - tau)||^2
    const Eigen::Vector3d f = a.completeOrthogonalDecomposition().solve(b);
    sum += (a * f - b).squaredNorm();
  }
  out.mean_chi2 = sum / static_cast<double>(contacts.size());
  out.scale = std::max(1.0, out.mean_chi2 / out.dof);
  return out;
}

ContactLocaliser::ContactLocaliser(const Model& model, const LocalisationOptions& options)
    : model_(model), options_(options) {
  if (const std::string e = ValidateModel(model_); !e.empty()) {
    throw InputError("", 0, "model", "localiser model: " + e);
  }
  if (std::string e; !options_.IsValid(&e)) {
    throw InputError("", 0, "localisation options", e);
  }
}

Localisation ContactLocaliser::Localise(const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                                        const Eigen::MatrixXd& cov) const {
  const int nq = model_.nq();
  CHECK_EQ(q.size(), nq) << "q: expected " << nq << ", got " << q.size();
  CHECK_EQ(tau.size(), nq) << "tau: expected " << nq << ", got " << tau.size();
  CHECK(cov.rows() == nq && cov.cols() == nq) << "cov: expected " << nq << "x" << nq;
  const Eigen::MatrixXd l_inv = InverseCholeskyFactor(cov);
  const Eigen::VectorXd tau_white = l_inv * tau;

  FixedPose pose;
  pose.q = q;
  CalcKinematics(model_, pose.q, &pose.kin);
  pose.q_jet = q.cast<Jet4>();
  CalcKinematics(model_, pose.q_jet, &pose.kin_jet);

  Localisation out;
  Eigen::Matrix3Xd jv(3, nq);
  for (int seg = 0; seg < model_.num_segments(); ++seg) {
    for (double s0 : options_.starts) {
      // Start: the weighted least-squares force at s0, min ||L^-1 (Jc^T f - tau)||.
      CalcBodyPoint(model_, pose.q, pose.kin, seg, s0, &jv);
      const Eigen::MatrixXd a = l_inv * jv.transpose();
      Eigen::Vector3d f = a.completeOrthogonalDecomposition().solve(tau_white);
      double s = s0;
      ceres::Problem::Options po;
      ceres::Problem problem(po);
      problem.AddResidualBlock(
          ContactFitResidual::Create(&model_, &pose, &l_inv, &tau_white, seg), nullptr, &s,
          f.data());
      problem.SetParameterLowerBound(&s, 0, 0.0);
      problem.SetParameterUpperBound(&s, 0, 1.0);
      ceres::Solver::Options so;
      so.linear_solver_type = ceres::DENSE_QR;
      so.max_num_iterations = options_.max_iterations;
      so.function_tolerance = 1e-14;
      so.gradient_tolerance = 1e-14;
      so.parameter_tolerance = 1e-12;
      so.logging_type = ceres::SILENT;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      if (!summary.IsSolutionUsable() || !std::isfinite(s) || !f.allFinite()) {
        ++out.solver_failures;
        continue;
      }
      ContactCandidate c;
      c.segment = seg;
      c.s = std::clamp(s, 0.0, 1.0);
      c.force = f;
      c.point = CalcBodyPoint(model_, pose.q, pose.kin, seg, c.s, &jv);
      const Eigen::VectorXd r = jv.transpose() * f - tau;
      c.residual_norm = r.norm();
      c.chi2 = (l_inv * r).squaredNorm();
      out.candidates.push_back(c);
    }
  }
  std::sort(out.candidates.begin(), out.candidates.end(),
            [](const ContactCandidate& x, const ContactCandidate& y) { return x.chi2 < y.chi2; });
  out.runner_up.segment = -1;
  out.runner_up.chi2 = std::numeric_limits<double>::infinity();
  if (out.candidates.empty()) {
    out.best.segment = -1;
    out.best.chi2 = std::numeric_limits<double>::infinity();
    return out;
  }
  out.best = out.candidates.front();
  // Nested models: a force on segment j > i can also explain coordinates of segments
  // i+1..j. Prefer the most proximal segment whose best candidate is not significantly
  // worse than the overall best: chi2_i - chi2_min below the (1 - proximal_level) quantile
  // of chi-square with the extra coordinates as degrees of freedom (likelihood ratio).
  if (options_.proximal_level > 0.0) {
    const int per_segment = nq / model_.num_segments();
    for (int seg = 0; seg < out.best.segment; ++seg) {
      const ContactCandidate* c = nullptr;
      for (const ContactCandidate& x : out.candidates) {
        if (x.segment == seg) {
          c = &x;
          break;
        }
      }
      if (!c) continue;
      const int dof = (out.best.segment - seg) * per_segment;
      // The distal best within min_separation of the junction with the next-proximal
      // segment: the evidence is scaled down by the calibrated overdispersion.
      const bool at_junction =
          seg == out.best.segment - 1 && out.best.s <= options_.min_separation;
      const double scale = at_junction ? options_.junction_chi2_scale : 1.0;
      if (c->chi2 - out.candidates.front().chi2 <
          scale * ChiSquareQuantile(1.0 - options_.proximal_level, dof)) {
        out.best = *c;
        break;
      }
    }
  }
  for (const ContactCandidate& c : out.candidates) {
    if (std::abs(c.arc() - out.best.arc()) > options_.min_separation) {
      out.runner_up = c;
      break;
    }
  }
  out.ambiguous = out.runner_up.segment >= 0 &&
                  out.runner_up.chi2 - out.best.chi2 < options_.ambiguity_chi2;
  return out;
}

// Each candidate's own residual r = Jc^T f - tau, weighed with cov exactly as Localise
// weighs it (the same L^-1 and operations: with Localise's cov, chi2 == best.chi2).
LocalisationScore ContactLocaliser::Score(const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                                          const Localisation& localisation,
                                          const Eigen::MatrixXd& cov) const {
  const int nq = model_.nq();
  CHECK_EQ(q.size(), nq) << "q: expected " << nq << ", got " << q.size();
  CHECK_EQ(tau.size(), nq) << "tau: expected " << nq << ", got " << tau.size();
  CHECK(cov.rows() == nq && cov.cols() == nq) << "cov: expected " << nq << "x" << nq;
  LocalisationScore out;
  const ContactCandidate& best = localisation.best;
  if (best.segment < 0) {
    out.chi2 = std::numeric_limits<double>::infinity();
    out.p_value = 0.0;
    return out;
  }
  const Eigen::MatrixXd l_inv = InverseCholeskyFactor(cov);
  Kinematics kin;
  CalcKinematics(model_, q, &kin);
  Eigen::Matrix3Xd jv(3, nq);
  auto chi2_of = [&](const ContactCandidate& c) {
    CalcBodyPoint(model_, q, kin, c.segment, c.s, &jv);
    const Eigen::VectorXd r = jv.transpose() * c.force - tau;
    return (l_inv * r).squaredNorm();
  };
  out.chi2 = chi2_of(best);
  out.dof = nq - ColumnRank(FittedDirections(model_, q, best));
  out.p_value = out.dof > 0 ? ChiSquareSurvival(out.chi2, out.dof) : 1.0;
  for (const ContactCandidate& c : localisation.candidates) {
    if (std::abs(c.arc() - best.arc()) <= options_.min_separation) continue;
    if (const double x = chi2_of(c); x < out.runner_up_chi2) {
      out.runner_up_chi2 = x;
      out.runner_up_segment = c.segment;
      out.runner_up_s = c.s;
    }
  }
  out.ambiguous = out.runner_up_segment >= 0 &&
                  out.runner_up_chi2 - out.chi2 < options_.ambiguity_chi2;
  return out;
}

}  // namespace softdob
