#include "learning/marginal_likelihood.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <numbers>
#include <vector>

namespace softdob::learning {

double CalcGlsAndAlpha(int n, const Eigen::MatrixXd& L, const Eigen::MatrixXd& W,
                       const Eigen::VectorXd& v, Eigen::VectorXd* beta, Eigen::VectorXd* alpha) {
  const Eigen::Index q = W.cols();
  CHECK_GE(W.rows(), n);
  CHECK_GE(v.size(), n);
  Eigen::VectorXd rw = v.head(n);
  if (q > 0) {
    // beta = argmin |v - W beta| = (W^T W)^-1 W^T v; the complete orthogonal decomposition
    // gives the minimum-norm solution when W is rank deficient.
    const auto Wn = W.topRows(n);
    *beta = Wn.completeOrthogonalDecomposition().solve(v.head(n));
    // rw = v - W beta.
    rw.noalias() -= Wn * *beta;
  } else {
    beta->resize(0);
  }
  // alpha = L^-T rw.
  *alpha = rw;
  L.topLeftCorner(n, n).triangularView<Eigen::Lower>().transpose().solveInPlace(*alpha);
  return rw.squaredNorm();
}

namespace {

// The gradient loop over the lower triangle of K^-1 (Kinv) and alpha. Kernel-specific
// branches are hoisted out of the pair loop through the template parameter.
template <KernelType kType>
void AccumulateGradient(const Kernel& kernel, double noise_variance, const Eigen::MatrixXd& Xt,
                        const Eigen::MatrixXd& Kinv, const Eigen::VectorXd& alpha,
                        Eigen::VectorXd* gradient) {
  const int p = kernel.input_dim();
  const Eigen::Index n = Xt.cols();
  const double sf2 = kernel.signal_variance();
  const Eigen::VectorXd& il2 = kernel.inverse_squared_length_scales();
  double g_sf2 = 0.0;
  double trace_w = 0.0;
  Eigen::VectorXd g_l = Eigen::VectorXd::Zero(p);
  std::vector<double> diff2(p);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* xj = Xt.col(j).data();
    const double* kinv_j = Kinv.col(j).data();
    const double aj = alpha[j];
    // Diagonal: W_jj = alpha_j^2 - Kinv_jj, k(x_j, x_j) = sf2, no length-scale term.
    const double wjj = aj * aj - kinv_j[j];
    trace_w += wjj;
    g_sf2 += 0.5 * wjj * sf2;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double* xi = Xt.col(i).data();
      double r2 = 0.0;
      for (int d = 0; d < p; ++d) {
        const double diff = xi[d] - xj[d];
        diff2[d] = diff * diff * il2[d];
        r2 += diff2[d];
      }
      // Symmetric pair (i, j) and (j, i): the 1/2 of the trace cancels the 2.
      const double w = alpha[i] * aj - kinv_j[i];
      double corr, weight;
      if constexpr (kType == KernelType::kSquaredExponential) {
        corr = std::exp(-0.5 * r2);
        weight = corr;
      } else {
        const double s = std::sqrt(5.0 * r2);
        const double e = std::exp(-s);
        corr = (1.0 + s + s * s / 3.0) * e;
        weight = (5.0 / 3.0) * (1.0 + s) * e;
      }
      g_sf2 += w * sf2 * corr;
      const double c = w * sf2 * weight;
      for (int d = 0; d < p; ++d) g_l[d] += c * diff2[d];
    }
  }
  gradient->resize(p + 2);
  (*gradient)[0] = g_sf2;
  gradient->segment(1, p) = g_l;
  (*gradient)[p + 1] = 0.5 * noise_variance * trace_w;
}

}  // namespace

double CalcLogMarginalLikelihood(KernelType kernel_type, MeanType mean, const JitterOptions& jitter,
                                 const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y,
                                 const Eigen::VectorXd& theta, Eigen::VectorXd* gradient,
                                 LmlWorkspace* ws) {
  const int p = static_cast<int>(Xt.rows());
  const int n = static_cast<int>(Xt.cols());
  CHECK_EQ(y.size(), n) << "expected " << n << " targets, got " << y.size();
  CHECK_EQ(theta.size(), p + 2) << "expected " << p + 2 << " hyperparameters, got " << theta.size();
  const Hyperparameters h = Hyperparameters::Unpack(theta);
  const Kernel kernel(kernel_type, h);
  const double sn2 = h.noise_variance();

  // K = k(X, X) + sigma_n^2 I, then K + jitter I = L L^T.
  kernel.CalcGram(Xt, &ws->L);
  ws->L.diagonal().array() += sn2;
  ws->jitter = CholeskyWithJitter(jitter, &ws->L);

  // W = L^-1 H, v = L^-1 y, then beta, alpha (GLS mean).
  CalcBasisMatrix(mean, Xt, n, &ws->H);
  const auto Lv = ws->L.triangularView<Eigen::Lower>();
  ws->W = ws->H;
  if (ws->W.cols() > 0) Lv.solveInPlace(ws->W);
  ws->v = y;
  Lv.solveInPlace(ws->v);
  const double quad = CalcGlsAndAlpha(n, ws->L, ws->W, ws->v, &ws->beta, &ws->alpha);

  // log p = -1/2 r^T K^-1 r - sum log L_ii - n/2 log 2 pi.
  const double log_det_half = ws->L.diagonal().array().log().sum();
  const double lml =
      -0.5 * quad - log_det_half - 0.5 * n * std::log(2.0 * std::numbers::pi);

  if (gradient != nullptr) {
    // K^-1 from the factor (lower triangle), then 1/2 tr((alpha alpha^T - K^-1) dK).
    ws->Kinv = ws->L;
    InvertFromCholeskyInPlace(ws->Kinv);
    if (kernel_type == KernelType::kSquaredExponential) {
      AccumulateGradient<KernelType::kSquaredExponential>(kernel, sn2, Xt, ws->Kinv, ws->alpha,
                                                          gradient);
    } else {
      AccumulateGradient<KernelType::kMatern52>(kernel, sn2, Xt, ws->Kinv, ws->alpha, gradient);
    }
  }
  return lml;
}

}  // namespace softdob::learning
