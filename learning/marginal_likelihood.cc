#include "learning/marginal_likelihood.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <numbers>
#include <vector>

#include "learning/internal/dense_kernels.h"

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

// The gradient: the diagonal terms here, the strict lower triangle of K^-1 (Kinv) and
// alpha in AccumulateLmlGradient (dense_kernels.h, one column at a time, vectorised over
// i > j, on the selected DenseIsa).
void AccumulateGradient(const Kernel& kernel, double noise_variance, const Eigen::MatrixXd& X,
                        const Eigen::MatrixXd& Kinv, const Eigen::VectorXd& alpha,
                        Eigen::VectorXd* gradient) {
  const int p = kernel.input_dim();
  const Eigen::Index n = X.rows();
  const double sf2 = kernel.signal_variance();
  // Diagonal: W_jj = alpha_j^2 - Kinv_jj, k(x_j, x_j) = sf2, no length-scale term.
  const double trace_w = (alpha.array().square() - Kinv.diagonal().array()).sum();
  double g_sf2 = 0.5 * sf2 * trace_w;
  Eigen::VectorXd g_l = Eigen::VectorXd::Zero(p);
  const int type = kernel.type() == KernelType::kSquaredExponential ? 0 : 1;
  ActiveDenseKernels().accumulate_lml_gradient(type, X.data(), n, X.outerStride(), p,
                                               kernel.inverse_squared_length_scales().data(), sf2,
                                               Kinv.data(), Kinv.outerStride(), alpha.data(), &g_sf2,
                                               g_l.data());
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
  ws->jitter = CholeskyWithJitter(jitter, &ws->L, ws->threads);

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
    // The factor is no longer needed: inverted in its own buffer, swapped into Kinv (the
    // former Kinv buffer is the next call's L).
    ws->Kinv.swap(ws->L);
    InvertFromCholeskyInPlace(ws->Kinv, ws->threads, &ws->inverse_work);
    ws->X = Xt.transpose();
    AccumulateGradient(kernel, sn2, ws->X, ws->Kinv, ws->alpha, gradient);
  }
  return lml;
}

}  // namespace softdob::learning
