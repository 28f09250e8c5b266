#include "learning/kernels.h"

#include <glog/logging.h>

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

void Kernel::CalcGram(const Eigen::MatrixXd& Xt, Eigen::MatrixXd* K) const {
  CHECK_EQ(Xt.rows(), input_dim()) << "expected " << input_dim() << " input rows, got " << Xt.rows();
  const Eigen::Index n = Xt.cols();
  K->resize(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* xj = Xt.col(j).data();
    (*K)(j, j) = signal_variance_;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double v = Eval(Xt.col(i).data(), xj);
      (*K)(i, j) = v;
      (*K)(j, i) = v;
    }
  }
}

void Kernel::CalcCross(const Eigen::MatrixXd& At, const Eigen::MatrixXd& Bt,
                       Eigen::MatrixXd* K) const {
  CHECK_EQ(At.rows(), input_dim()) << "expected " << input_dim() << " input rows, got " << At.rows();
  CHECK_EQ(Bt.rows(), input_dim()) << "expected " << input_dim() << " input rows, got " << Bt.rows();
  K->resize(At.cols(), Bt.cols());
  for (Eigen::Index j = 0; j < Bt.cols(); ++j) {
    for (Eigen::Index i = 0; i < At.cols(); ++i) {
      (*K)(i, j) = Eval(At.col(i).data(), Bt.col(j).data());
    }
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
