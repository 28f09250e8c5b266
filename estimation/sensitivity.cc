#include "estimation/sensitivity.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "estimation/change_test.h"
#include "estimation/estimator.h"
#include "problems/errors.h"
#include "problems/kinematics.h"

namespace softdob {

double NoncentralChiSquareSurvival(double x, int dof, double lambda) {
  CHECK_GE(dof, 1);
  CHECK_GE(lambda, 0.0);
  if (lambda == 0.0) return ChiSquareSurvival(x, dof);
  // Sum from the Poisson mode outwards until the weights vanish.
  const double m = 0.5 * lambda;
  const int mode = static_cast<int>(std::floor(m));
  auto weight = [&](int j) { return std::exp(-m + j * std::log(m) - std::lgamma(j + 1.0)); };
  double sum = 0.0;
  for (int j = mode; j >= 0; --j) {
    const double w = weight(j);
    sum += w * ChiSquareSurvival(x, dof + 2 * j);
    if (w < 1e-16) break;
  }
  for (int j = mode + 1;; ++j) {
    const double w = weight(j);
    sum += w * ChiSquareSurvival(x, dof + 2 * j);
    if (w < 1e-16 && j > mode + 10) break;
  }
  return std::min(1.0, sum);
}

double NoncentralityForPower(double threshold, int dof, double power) {
  CHECK(power > 0.0 && power < 1.0) << "power must be in (0, 1)";
  double lo = 0.0, hi = std::max(1.0, threshold);
  while (NoncentralChiSquareSurvival(threshold, dof, hi) < power) hi *= 2.0;
  while (hi - lo > 1e-10 * hi) {
    const double mid = 0.5 * (lo + hi);
    (NoncentralChiSquareSurvival(threshold, dof, mid) < power ? lo : hi) = mid;
  }
  return hi;
}

Eigen::MatrixXd OnsetWindowCovariance(const DetectorOptions& o, const Eigen::MatrixXd& noise_cov, double gamma,
                                      double h, double within) {
  CHECK_GE(within, o.min_window - 1e-12) << "the sensitivity's time must reach the shortest window";
  CHECK(h > 0.0 && gamma > 0.0);
  const int k = std::max(1, static_cast<int>(std::lround(o.block / h)));
  int n = std::max(1, static_cast<int>(std::lround(o.min_window / o.block)));
  while (2 * n * o.block <= std::min(within, o.max_window) + 1e-9) n *= 2;
  const double nw = double(n) * k;
  const double nr = double(std::max(1L, std::lround(o.reference_window / o.block))) * k;
  const double a = std::exp(-gamma * h), c = (1.0 + a) / (1.0 - a);
  Eigen::MatrixXd C = c * (1.0 / nw + 1.0 / nr) * noise_cov;
  if (o.white_noise.size() > 0) C.diagonal() += WhiteNoiseWeight(a, nw, nr) * o.white_noise;
  if (o.load_model.size() > 0) C.diagonal() += o.load_model.col(0);
  return C;
}

std::vector<SensitivityPoint> CalcSensitivity(const Model& model, const Eigen::VectorXd& q,
                                              const Eigen::MatrixXd& window_cov, double threshold,
                                              double probability, int cells) {
  const int nq = model.nq();
  CHECK_EQ(q.size(), nq);
  CHECK(window_cov.rows() == nq && window_cov.cols() == nq);
  CHECK_GE(cells, 1);
  const double lambda = NoncentralityForPower(threshold, nq, probability);
  const Eigen::LLT<Eigen::MatrixXd> llt(window_cov);
  CHECK(llt.info() == Eigen::Success) << "window covariance not positive definite";
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Matrix3X<double> jv;
  Eigen::Matrix3d r;
  std::vector<SensitivityPoint> out;
  for (int seg = 0; seg < model.num_segments(); ++seg) {
    for (int i = 0; i < cells; ++i) {
      SensitivityPoint p;
      p.segment = seg;
      p.s = (i + 0.5) / cells;
      CalcBodyPoint(model, q, kin, seg, p.s, &jv, nullptr, &r);
      const Eigen::MatrixXd jn = jv.transpose() * r.leftCols<2>();  // nq x 2: the normals' torques
      const Eigen::MatrixXd w = llt.matrixL().solve(jn);
      const Eigen::Matrix2d m = w.transpose() * w;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);
      const double lo = eig.eigenvalues()[0], hi = eig.eigenvalues()[1];
      const double inf = std::numeric_limits<double>::infinity();
      p.f_best = hi > 0.0 ? std::sqrt(lambda / hi) : inf;
      p.f_worst = lo > 1e-12 * hi && lo > 0.0 ? std::sqrt(lambda / lo) : inf;
      out.push_back(p);
    }
  }
  return out;
}

std::vector<std::string> SensitivityColumns() { return {"t", "segment", "s", "f_best", "f_worst"}; }

Eigen::MatrixXd SensitivityTable(const Estimator& est, const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
                                 const Eigen::VectorXd& gamma, double interval, double within,
                                 double probability, int cells) {
  const ContactDetector* d = est.detector();
  if (!d || d->change_threshold() <= 0.0) {
    throw InputError("", 0, "--sensitivity", "needs the change detector (--detector=change) and a covariance");
  }
  if (!(interval > 0.0)) throw InputError("", 0, "--sensitivity_interval", "must be positive");
  if (!(within >= d->options().min_window)) {
    throw InputError("", 0, "--sensitivity_within", "must be at least the shortest onset window (0.2 s)");
  }
  if (!(probability > 0.0 && probability < 1.0)) throw InputError("", 0, "--sensitivity_probability", "must be in (0, 1)");
  CHECK_EQ(q.rows(), t.size());
  CHECK_EQ(gamma.size(), t.size());
  const TauCovarianceModel& cov = *est.options().covariance;
  const double h = t.size() > 1 ? (t[t.size() - 1] - t[0]) / (t.size() - 1) : 0.01;
  std::vector<Eigen::RowVectorXd> rows;
  double next = t.size() > 0 ? t[0] : 0.0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (t[k] < next - 1e-9) continue;
    next = t[k] + interval;
    const Eigen::MatrixXd noise = 0.5 * gamma[k] * cov.noise_intensity;
    const Eigen::MatrixXd C = OnsetWindowCovariance(d->options(), noise, gamma[k], h, within);
    for (const SensitivityPoint& p :
         CalcSensitivity(est.model(), q.row(k).transpose(), C, d->change_threshold(), probability, cells)) {
      Eigen::RowVectorXd r(5);
      r << t[k], p.segment + 1, p.s, p.f_best, p.f_worst;
      rows.push_back(r);
    }
  }
  Eigen::MatrixXd table(rows.size(), 5);
  for (size_t i = 0; i < rows.size(); ++i) table.row(i) = rows[i];
  return table;
}

}  // namespace softdob
