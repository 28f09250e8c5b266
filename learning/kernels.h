#ifndef SOFTDOB_LEARNING_KERNELS_H_
#define SOFTDOB_LEARNING_KERNELS_H_

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace softdob::learning {

// Stationary ARD kernels k(x, x') = sigma_f^2 g(r), with the scaled distance
//   r^2 = sum_d (x_d - x'_d)^2 / l_d^2,
//   squared exponential: g(r) = exp(-r^2 / 2),
//   Matern 5/2:          g(r) = (1 + s + s^2 / 3) exp(-s),  s = sqrt(5) r.
// Observation noise sigma_n^2 is added on the diagonal of the training covariance only.
enum class KernelType { kSquaredExponential, kMatern52 };

// "se" or "matern52" (the CLI and the model file spelling).
std::string KernelName(KernelType type);
std::optional<KernelType> ParseKernelType(std::string_view name);

// The hyperparameters of one output, positive by construction (log-parametrised).
// Packed vector theta, size p + 2, in this order (the fit, the gradient and the model file
// all use it):
//   theta = [log sigma_f^2, log l_1, ..., log l_p, log sigma_n^2].
struct Hyperparameters {
  double log_signal_variance = 0.0;   // log sigma_f^2
  Eigen::VectorXd log_length_scales;  // log l_d, size p
  double log_noise_variance = -4.6;   // log sigma_n^2

  int input_dim() const { return static_cast<int>(log_length_scales.size()); }
  double signal_variance() const { return std::exp(log_signal_variance); }
  double noise_variance() const { return std::exp(log_noise_variance); }
  Eigen::VectorXd length_scales() const { return log_length_scales.array().exp(); }

  static int PackedSize(int input_dim) { return input_dim + 2; }
  Eigen::VectorXd Pack() const;
  // CHECKs theta.size() >= 3 (p >= 1).
  static Hyperparameters Unpack(const Eigen::VectorXd& theta);
};

// A kernel with fixed hyperparameters; cheap to construct (no allocation beyond p numbers).
// Points are columns: Xt is p x n (inputs transposed), which keeps one point's coordinates
// contiguous in memory.
class Kernel {
 public:
  Kernel(KernelType type, const Hyperparameters& h);

  KernelType type() const { return type_; }
  int input_dim() const { return static_cast<int>(inv_sq_length_.size()); }
  double signal_variance() const { return signal_variance_; }
  // 1 / l_d^2, size p.
  const Eigen::VectorXd& inverse_squared_length_scales() const { return inv_sq_length_; }

  // g(r) from r^2 (r2 >= 0).
  double Correlation(double r2) const {
    if (type_ == KernelType::kSquaredExponential) return std::exp(-0.5 * r2);
    const double s = std::sqrt(5.0 * r2);
    return (1.0 + s + s * s / 3.0) * std::exp(-s);
  }
  // G(r) such that d k / d log l_d = sigma_f^2 G(r) (x_d - x'_d)^2 / l_d^2:
  //   SE: G = exp(-r^2/2);  Matern 5/2: G = (5/3) (1 + s) exp(-s).
  // (No division by r: the Matern derivative is smooth at r = 0.)
  double LengthScaleWeight(double r2) const {
    if (type_ == KernelType::kSquaredExponential) return std::exp(-0.5 * r2);
    const double s = std::sqrt(5.0 * r2);
    return (5.0 / 3.0) * (1.0 + s) * std::exp(-s);
  }

  // r^2 between columns a and b (size p each).
  double ScaledSquaredDistance(const double* a, const double* b) const {
    double r2 = 0.0;
    for (int d = 0; d < inv_sq_length_.size(); ++d) {
      const double diff = a[d] - b[d];
      r2 += diff * diff * inv_sq_length_[d];
    }
    return r2;
  }
  double Eval(const double* a, const double* b) const {
    return signal_variance_ * Correlation(ScaledSquaredDistance(a, b));
  }

  // g = g(r) elementwise from r^2 (vectorised).
  void CalcCorrelations(const Eigen::ArrayXd& r2, Eigen::ArrayXd* g) const;
  // K = k(Xt, Xt), n x n, both triangles filled, no noise. CHECKs Xt.rows() == p.
  void CalcGram(const Eigen::MatrixXd& Xt, Eigen::MatrixXd* K) const;
  // K = k(At, Bt), n x m. CHECKs sizes.
  void CalcCross(const Eigen::MatrixXd& At, const Eigen::MatrixXd& Bt, Eigen::MatrixXd* K) const;
  // D2(i, d) = (P(i, d) - x_d)^2 for the first m rows of P (m x p, one dimension
  // contiguous): the part of a kernel vector that outputs with the same inputs share.
  static void CalcSquaredDifferences(const Eigen::MatrixXd& P, int m, const double* x,
                                     Eigen::MatrixXd* D2);
  // k_i = sigma_f^2 g(r_i), r_i^2 = sum_d D2(i, d) / l_d^2, i < m (k resized to m).
  void CalcFromSquaredDifferences(const Eigen::MatrixXd& D2, int m, Eigen::ArrayXd* r2,
                                  Eigen::VectorXd* k) const;
  // k = k(Xt(:, 0..n-1), x), size n (resized). Only the first n columns of Xt are read.
  void CalcCrossVector(const Eigen::MatrixXd& Xt, int n, const double* x, Eigen::VectorXd* k) const;

 private:
  KernelType type_;
  double signal_variance_;
  Eigen::VectorXd inv_sq_length_;
};

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_KERNELS_H_
