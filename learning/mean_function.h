#ifndef SOFTDOB_LEARNING_MEAN_FUNCTION_H_
#define SOFTDOB_LEARNING_MEAN_FUNCTION_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

namespace softdob::learning {

// Mean functions m(x) = h(x)^T beta with basis
//   zero:     h(x) = []            (q = 0)
//   constant: h(x) = [1]           (q = 1, MATLAB fitrgp's default, used by the paper)
//   linear:   h(x) = [1, x_1..x_p] (q = p + 1).
// beta is not a free hyperparameter: for given kernel hyperparameters it is the
// generalised-least-squares estimate (the maximiser of the marginal likelihood in beta),
//   beta_hat = (H^T K^-1 H)^-1 H^T K^-1 y,
// as in fitrgp's explicit basis. By the envelope theorem the gradient of the profiled
// likelihood in theta is the gradient at fixed beta = beta_hat.
enum class MeanType { kZero, kConstant, kLinear };

// "zero", "constant", "linear".
std::string MeanName(MeanType type);
std::optional<MeanType> ParseMeanType(std::string_view name);

// q, the number of basis functions.
int NumBasis(MeanType type, int input_dim);

// Writes h(x) (size q) for the point x (size p) into h[0..q-1].
void CalcBasis(MeanType type, int input_dim, const double* x, double* h);

// H (n x q) for the first n columns of Xt (p x >= n).
void CalcBasisMatrix(MeanType type, const Eigen::MatrixXd& Xt, int n, Eigen::MatrixXd* H);

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_MEAN_FUNCTION_H_
