#include "learning/internal/data_checks.h"

#include <cmath>
#include <sstream>
#include <string>

#include "learning/errors.h"

namespace softdob::learning {

namespace {

std::string Num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

void CheckTrainingData(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, int min_samples,
                       int expected_p, int expected_r) {
  if (X.rows() != Y.rows()) {
    throw DataError("inputs and outputs differ in number of samples: expected " +
                    std::to_string(X.rows()) + " output rows, got " + std::to_string(Y.rows()));
  }
  if (X.cols() == 0) throw DataError("no input columns");
  if (Y.cols() == 0) throw DataError("no output columns");
  if (expected_p >= 0 && X.cols() != expected_p) {
    throw DataError("expected " + std::to_string(expected_p) + " input columns, got " +
                    std::to_string(X.cols()));
  }
  if (expected_r >= 0 && Y.cols() != expected_r) {
    throw DataError("expected " + std::to_string(expected_r) + " output columns, got " +
                    std::to_string(Y.cols()));
  }
  if (X.rows() < min_samples) {
    throw DataError("expected at least " + std::to_string(min_samples) + " training samples, got " +
                    std::to_string(X.rows()));
  }
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    for (Eigen::Index d = 0; d < X.cols(); ++d) {
      if (!std::isfinite(X(i, d))) {
        throw DataError("training row " + std::to_string(i) + " (0-based): input column " +
                            std::to_string(d) + " is " + Num(X(i, d)),
                        static_cast<int>(i));
      }
    }
    for (Eigen::Index d = 0; d < Y.cols(); ++d) {
      if (!std::isfinite(Y(i, d))) {
        throw DataError("training row " + std::to_string(i) + " (0-based): output column " +
                            std::to_string(d) + " is " + Num(Y(i, d)),
                        static_cast<int>(i));
      }
    }
  }
}

void CheckSample(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y, int p,
                 int r) {
  if (x.size() != p) {
    throw DataError("appended input: expected " + std::to_string(p) + " values, got " +
                    std::to_string(x.size()));
  }
  if (y.size() != r) {
    throw DataError("appended output: expected " + std::to_string(r) + " values, got " +
                    std::to_string(y.size()));
  }
  if (!x.allFinite() || !y.allFinite()) throw DataError("appended sample holds a non-finite value");
}

void CheckQuery(const Eigen::Ref<const Eigen::VectorXd>& x, int p) {
  if (x.size() != p) {
    throw DataError("query point: expected " + std::to_string(p) + " values, got " +
                    std::to_string(x.size()));
  }
  if (!x.allFinite()) throw DataError("query point holds a non-finite value");
}

}  // namespace softdob::learning
