#ifndef SOFTDOB_TESTS_TEST_MATCHERS_H_
#define SOFTDOB_TESTS_TEST_MATCHERS_H_

// Matrix comparison for the GoogleTest suites (header-only), shared by every module's test
// helpers (tests/estimation/test_util.h, tests/learning/test_util.h,
// tests/problems/test_models.h):
//     EXPECT_TRUE(softdob::testing::MatricesNear(a, b, tol));
// a and b: any Eigen expressions of the same shape with real scalars. Passes when every
// entry has |a_ij - b_ij| <= tol or a_ij == b_ij (so equal infinities match); a NaN on
// either side fails wherever it is. (A max-based test, (a - b).cwiseAbs().maxCoeff() <= tol
// or lpNorm<Infinity>, does not: Eigen's maxCoeff skips a NaN that is not the first entry.)
// On failure the message gives the largest difference and its entry, how many entries
// fail, and both matrices at full precision (drake's CompareMatrices).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <sstream>

namespace softdob::testing {

template <typename A, typename B>
::testing::AssertionResult MatricesNear(const Eigen::DenseBase<A>& a_in,
                                        const Eigen::DenseBase<B>& b_in, double tolerance) {
  const Eigen::MatrixXd a = a_in.derived().template cast<double>().matrix();
  const Eigen::MatrixXd b = b_in.derived().template cast<double>().matrix();
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  if (!(tolerance >= 0)) return ::testing::AssertionFailure() << "tolerance " << tolerance;
  Eigen::Index failing = 0, worst_i = -1, worst_j = -1;
  double worst = 0.0;
  bool nan = false;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      if (a(i, j) == b(i, j)) continue;
      const double d = std::abs(a(i, j) - b(i, j));
      if (d <= tolerance) continue;
      ++failing;
      if (std::isnan(d)) {  // NaN entry, or inf - inf
        if (!nan) worst_i = i, worst_j = j;
        nan = true;
      } else if (!nan && d > worst) {
        worst = d, worst_i = i, worst_j = j;
      }
    }
  }
  if (failing == 0) return ::testing::AssertionSuccess();
  std::ostringstream os;
  const Eigen::IOFormat full(Eigen::FullPrecision);
  if (nan) {
    os << "NaN difference at (" << worst_i << ", " << worst_j << ")";
  } else {
    os << "max |a - b| = " << worst << " at (" << worst_i << ", " << worst_j << ") > "
       << tolerance;
  }
  os << "; " << failing << " of " << a.size() << " entries differ by more than " << tolerance
     << "\na =\n" << a.format(full) << "\nb =\n" << b.format(full);
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace softdob::testing

#endif  // SOFTDOB_TESTS_TEST_MATCHERS_H_
