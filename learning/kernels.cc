#include "learning/kernels.h"

#include <glog/logging.h>

#include "learning/cholesky.h"
#include "learning/internal/dense_kernels.h"

namespace softdob::learning {

std::string KernelName(KernelType type) {
  return type == KernelType::kSquaredExponential ? "se" : "matern52";
}

std::optional<KernelType> ParseKernelType(std::string_view name) {
  if (name == "se") return KernelType::kSquaredExponential;
  if (name == "matern52") return KernelType::kMatern52;
  return std::nullopt;
}

Eigen::VectorXd Hyperparameters::Pack() const {
  const int p = input_dim();
  Eigen::VectorXd theta(p + 2);
  theta[0] = log_signal_variance;
  theta.segment(1, p) = log_length_scales;
  theta[p + 1] = log_noise_variance;
  return theta;
}

Hyperparameters Hyperparameters::Unpack(const Eigen::VectorXd& theta) {
  CHECK_GE(theta.size(), 3) << "theta = [log sf2, log l (p >= 1), log sn2]";
  const int p = static_cast<int>(theta.size()) - 2;
  Hyperparameters h;
  h.log_signal_variance = theta[0];
  h.log_length_scales = theta.segment(1, p);
  h.log_noise_variance = theta[p + 1];
  return h;
}

Kernel::Kernel(KernelType type, const Hyperparameters& h)
    : type_(type),
      signal_variance_(h.signal_variance()),
      inv_sq_length_((-2.0 * h.log_length_scales.array()).exp().matrix()) {
  CHECK_GE(h.input_dim(), 1);
}

void Kernel::CalcCorrelations(const Eigen::ArrayXd& r2, Eigen::ArrayXd* g) const {
  if (type_ == KernelType::kSquaredExponential) {
    *g = (-0.5 * r2).exp();
  } else {
    const Eigen::ArrayXd s = (5.0 * r2).sqrt();
    *g = (1.0 + s + s.square() / 3.0) * (-s).exp();
  }
}

void Kernel::CalcGram(const Eigen::MatrixXd& Xt, Eigen::MatrixXd* K) const {
  CHECK_EQ(Xt.rows(), input_dim()) << "expected " << input_dim() << " input rows, got " << Xt.rows();
  const Eigen::Index n = Xt.cols();
  K->resize(n, n);
  // The lower triangle (GramLower, dense_kernels.h, on the selected DenseIsa), then mirrored
  // to the upper one.
  const Eigen::MatrixXd X = Xt.transpose();
  const int type = type_ == KernelType::kSquaredExponential ? 0 : 1;
  ActiveDenseKernels().gram_lower(type, X.data(), n, n, input_dim(), inv_sq_length_.data(),
                                  signal_variance_, K->data(), n);
  K->triangularView<Eigen::StrictlyUpper>() = K->transpose();
}

void Kernel::CalcCross(const Eigen::MatrixXd& At, const Eigen::MatrixXd& Bt,
                       Eigen::MatrixXd* K) const {
  CHECK_EQ(At.rows(), input_dim()) << "expected " << input_dim() << " input rows, got " << At.rows();
  CHECK_EQ(Bt.rows(), input_dim()) << "expected " << input_dim() << " input rows, got " << Bt.rows();
  const Eigen::Index n = At.cols();
  K->resize(n, Bt.cols());
  const Eigen::MatrixXd A = At.transpose();
  Eigen::ArrayXd r2(n), g(n);
  for (Eigen::Index j = 0; j < Bt.cols(); ++j) {
    r2.setZero();
    for (int d = 0; d < input_dim(); ++d) {
      r2 += inv_sq_length_[d] * (A.col(d).array() - Bt(d, j)).square();
    }
    CalcCorrelations(r2, &g);
    K->col(j) = signal_variance_ * g;
  }
}

void Kernel::CalcSquaredDifferences(const Eigen::MatrixXd& P, int m, const double* x,
                                    Eigen::MatrixXd* D2) {
  CHECK_LE(m, P.rows());
  D2->resize(m, P.cols());
  for (Eigen::Index d = 0; d < P.cols(); ++d) {
    D2->col(d) = (P.col(d).head(m).array() - x[d]).square().matrix();
  }
}

void Kernel::CalcFromSquaredDifferences(const Eigen::MatrixXd& D2, int m, Eigen::ArrayXd* r2,
                                        Eigen::VectorXd* k) const {
  CHECK_EQ(D2.cols(), input_dim());
  CHECK_LE(m, D2.rows());
  r2->resize(m);
  r2->matrix().noalias() = D2.topRows(m) * inv_sq_length_;
  k->resize(m);
  if (type_ == KernelType::kSquaredExponential) {
    k->array() = signal_variance_ * (-0.5 * *r2).exp();
  } else {
    *r2 = (5.0 * *r2).sqrt();  // s
    k->array() = signal_variance_ * (1.0 + *r2 + r2->square() / 3.0) * (-*r2).exp();
  }
}

void Kernel::CalcCrossVector(const Eigen::MatrixXd& Xt, int n, const double* x,
                             Eigen::VectorXd* k) const {
  CHECK_EQ(Xt.rows(), input_dim());
  CHECK_LE(n, Xt.cols());
  k->resize(n);
  for (int i = 0; i < n; ++i) (*k)[i] = Eval(Xt.col(i).data(), x);
}

}  // namespace softdob::learning
