#ifndef SOFTDOB_LEARNING_INTERNAL_DATA_CHECKS_H_
#define SOFTDOB_LEARNING_INTERNAL_DATA_CHECKS_H_

#include <Eigen/Core>

namespace softdob::learning {

// Checks training data X (N x p) and Y (N x r) given by a user. Throws DataError:
//   "expected ... rows/columns, got ..." for mismatched sizes (expected_p / expected_r
//   < 0 means any), fewer than min_samples rows, p = 0 or r = 0, and
//   "training row i (0-based): input column d is nan" (DataError::row() = i) for the first
//   non-finite value.
void CheckTrainingData(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, int min_samples = 2,
                       int expected_p = -1, int expected_r = -1);

// Checks one sample appended online: x (p), y (r). Throws DataError on a size mismatch or a
// non-finite value (row() = -1).
void CheckSample(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y, int p,
                 int r);

// Checks one query point x (p): DataError on size mismatch or non-finite value.
void CheckQuery(const Eigen::Ref<const Eigen::VectorXd>& x, int p);

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_INTERNAL_DATA_CHECKS_H_
