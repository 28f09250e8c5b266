#ifndef SOFTDOB_LEARNING_ERRORS_H_
#define SOFTDOB_LEARNING_ERRORS_H_

#include <stdexcept>
#include <string>

namespace softdob::learning {

// Thrown for bad user data: a non-finite value in a training row, fewer than two samples,
// inputs and outputs of mismatched sizes, a model file that cannot be read or that was
// saved for a different input/output dimension. row() is the 0-based training row at
// fault, or -1 when the error is not about one row (callers reading a file map it to a
// file line). Programmer errors (wrong sizes passed by code we own) are CHECKs instead.
class DataError : public std::runtime_error {
 public:
  explicit DataError(const std::string& message, int row = -1)
      : std::runtime_error(message), row_(row) {}
  int row() const { return row_; }

 private:
  int row_;
};

// Thrown when a kernel matrix stays numerically non-positive-definite after the jitter
// escalation of CholeskyWithJitter (see cholesky.h) has been exhausted.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_ERRORS_H_
