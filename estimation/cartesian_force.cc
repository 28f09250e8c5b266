#include "estimation/cartesian_force.h"

#include <type_traits>

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "problems/errors.h"

namespace softdob {

bool CartesianMapOptions::IsValid(std::string* error) const {
  if (!(rel_tol > 0 && rel_tol < 1)) {
    *error = "rel_tol: must be in (0, 1), got " + std::to_string(rel_tol);
    return false;
  }
  if (!(damping >= 0) || !std::isfinite(damping)) {
    *error = "damping: must be non-negative and finite, got " + std::to_string(damping);
    return false;
  }
  return true;
}

CartesianForceMapper::CartesianForceMapper(const Model& model, const CartesianMapOptions& options)
    : model_(model),
      options_(options),
      jv_(3, model.nq()),
      jv_bounded_(3, UseBoundedSvd(model.nq()) ? model.nq() : 0),
      // Only the SVD in use is sized: JacobiSVD(3, cols) with cols < 3 trips Eigen's
      // fixed-size workspace assertion, so the other one stays default-constructed.
      svd_bounded_(UseBoundedSvd(model.nq())
                       ? Eigen::JacobiSVD<BoundedJacobian>(3, model.nq(),
                                                           Eigen::ComputeThinU | Eigen::ComputeThinV)
                       : Eigen::JacobiSVD<BoundedJacobian>()),
      svd_(UseBoundedSvd(model.nq())
               ? Eigen::JacobiSVD<Eigen::Matrix3Xd>()
               : Eigen::JacobiSVD<Eigen::Matrix3Xd>(3, model.nq(),
                                                    Eigen::ComputeThinU | Eigen::ComputeThinV)),
      vt_tau_(std::min(3, model.nq())),
      residual_(model.nq()) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("", 0, "cartesian map options", error);
}

CartesianForce CartesianForceMapper::Map(const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat,
                                         int segment, double s) {
  CHECK_EQ(q.size(), model_.nq()) << "q: expected " << model_.nq() << ", got " << q.size();
  CalcKinematics(model_, q, &kin_);
  return MapWithKinematics(q, tau_hat, segment, s);
}

void CartesianForceMapper::MapTips(const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat,
                                   std::vector<CartesianForce>* forces) {
  CHECK_EQ(q.size(), model_.nq()) << "q: expected " << model_.nq() << ", got " << q.size();
  CalcKinematics(model_, q, &kin_);
  forces->resize(model_.num_segments());
  for (int i = 0; i < model_.num_segments(); ++i) (*forces)[i] = MapWithKinematics(q, tau_hat, i, 1.0);
}

template <typename Svd>
void CartesianForceMapper::MapWithSvd(Svd* svd, const Eigen::VectorXd& tau_hat,
                                      CartesianForce* out) {
  // Jc = U S V^T  =>  pinv(Jc^T) = U S^+ V^T
  if constexpr (std::is_same_v<Svd, Eigen::JacobiSVD<BoundedJacobian>>) {
    svd->compute(jv_bounded_);
  } else {
    svd->compute(jv_);
  }
  // min(3, nq) singular values, descending (nq = 2 for a single two-coordinate segment).
  const int r = static_cast<int>(svd->singularValues().size());
  out->singular_values.head(r) = svd->singularValues();
  const double smax = out->singular_values[0];
  vt_tau_.noalias() = svd->matrixV().transpose() * tau_hat;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  const double l2 = options_.damping * options_.damping;
  for (int i = 0; i < r; ++i) {
    const double si = out->singular_values[i];
    const bool kept = smax > 0 && si > options_.rel_tol * smax;
    if (kept) ++out->rank;
    if (options_.method == CartesianMapOptions::Method::kTruncated) {
      if (kept) w[i] = vt_tau_[i] / si;
    } else if (si > 0) {
      w[i] = si * vt_tau_[i] / (si * si + l2);
    }
  }
  out->force = svd->matrixU() * w.head(r);
}

CartesianForce CartesianForceMapper::MapWithKinematics(const Eigen::VectorXd& q,
                                                       const Eigen::VectorXd& tau_hat,
                                                       int segment, double s) {
  CHECK(segment >= 0 && segment < model_.num_segments())
      << "segment: expected 0.." << model_.num_segments() - 1 << ", got " << segment;
  CHECK(s >= 0.0 && s <= 1.0) << "s: expected [0, 1], got " << s;
  CHECK_EQ(tau_hat.size(), model_.nq()) << "tau_hat: expected " << model_.nq() << ", got "
                                        << tau_hat.size();
  CartesianForce out;
  out.point = CalcBodyPoint(model_, q, kin_, segment, s, &jv_);
  if (UseBoundedSvd(model_.nq())) {
    jv_bounded_ = jv_;
    MapWithSvd(&svd_bounded_, tau_hat, &out);
  } else {
    MapWithSvd(&svd_, tau_hat, &out);
  }
  // residual = Jc^T f - tau_hat
  residual_.noalias() = jv_.transpose() * out.force;
  residual_ -= tau_hat;
  out.residual_norm = residual_.norm();
  return out;
}

}  // namespace softdob
