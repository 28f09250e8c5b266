#include "learning/mean_function.h"

#include <glog/logging.h>

namespace softdob::learning {

std::string MeanName(MeanType type) {
  switch (type) {
    case MeanType::kZero: return "zero";
    case MeanType::kConstant: return "constant";
    case MeanType::kLinear: return "linear";
  }
  return "zero";
}

std::optional<MeanType> ParseMeanType(std::string_view name) {
  if (name == "zero") return MeanType::kZero;
  if (name == "constant") return MeanType::kConstant;
  if (name == "linear") return MeanType::kLinear;
  return std::nullopt;
}

int NumBasis(MeanType type, int input_dim) {
  switch (type) {
    case MeanType::kZero: return 0;
    case MeanType::kConstant: return 1;
    case MeanType::kLinear: return input_dim + 1;
  }
  return 0;
}

void CalcBasis(MeanType type, int input_dim, const double* x, double* h) {
  if (type == MeanType::kZero) return;
  h[0] = 1.0;
  if (type == MeanType::kLinear) {
    for (int d = 0; d < input_dim; ++d) h[d + 1] = x[d];
  }
}

void CalcBasisMatrix(MeanType type, const Eigen::MatrixXd& Xt, int n, Eigen::MatrixXd* H) {
  CHECK_LE(n, Xt.cols());
  const int p = static_cast<int>(Xt.rows());
  const int q = NumBasis(type, p);
  H->resize(n, q);
  if (q == 0) return;
  H->col(0).setOnes();
  if (type == MeanType::kLinear) H->rightCols(p) = Xt.leftCols(n).transpose();
}

}  // namespace softdob::learning
