#include "learning/kernels.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "learning/cholesky.h"
#include "learning/internal/dense_kernels.h"
#include "learning/errors.h"
#include "tests/learning/test_util.h"

namespace softdob::learning {
namespace {

using testing::CompareMatrices;

Hyperparameters MakeH(double sf2, std::vector<double> l, double sn2) {
  Hyperparameters h;
  h.log_signal_variance = std::log(sf2);
  h.log_length_scales = Eigen::Map<Eigen::VectorXd>(l.data(), l.size()).array().log();
  h.log_noise_variance = std::log(sn2);
  return h;
}

TEST(KernelTest, ClosedFormValues) {
  const Hyperparameters h = MakeH(2.0, {0.5, 2.0}, 0.1);
  const double a[2] = {0.3, -1.0};
  const double b[2] = {0.1, 0.5};
  // r^2 = (0.2 / 0.5)^2 + (1.5 / 2)^2 = 0.16 + 0.5625.
  const double r2 = 0.16 + 0.5625;
  EXPECT_NEAR(Kernel(KernelType::kSquaredExponential, h).Eval(a, b), 2.0 * std::exp(-0.5 * r2), 1e-15);
  const double s = std::sqrt(5.0 * r2);
  EXPECT_NEAR(Kernel(KernelType::kMatern52, h).Eval(a, b), 2.0 * (1 + s + s * s / 3) * std::exp(-s),
              1e-15);
  // At r = 0 both equal sigma_f^2 (no NaN from the Matern square root).
  EXPECT_EQ(Kernel(KernelType::kMatern52, h).Eval(a, a), 2.0);
  EXPECT_EQ(Kernel(KernelType::kSquaredExponential, h).Eval(a, a), 2.0);
}

TEST(KernelTest, PackUnpackRoundTrip) {
  const Hyperparameters h = MakeH(2.0, {0.5, 2.0, 3.0}, 0.1);
  const Eigen::VectorXd theta = h.Pack();
  ASSERT_EQ(theta.size(), 5);
  EXPECT_EQ(theta[0], h.log_signal_variance);
  EXPECT_EQ(theta[4], h.log_noise_variance);
  const Hyperparameters back = Hyperparameters::Unpack(theta);
  EXPECT_TRUE(CompareMatrices(back.log_length_scales, h.log_length_scales, 0.0));
}

TEST(KernelTest, GramIsSymmetricAndMatchesCross) {
  Eigen::MatrixXd Xt = Eigen::MatrixXd::Random(3, 20);
  const Kernel k(KernelType::kMatern52, MakeH(1.5, {0.7, 1.1, 0.4}, 0.1));
  Eigen::MatrixXd G, C;
  k.CalcGram(Xt, &G);
  k.CalcCross(Xt, Xt, &C);
  EXPECT_TRUE(CompareMatrices(G, G.transpose(), 0.0));
  EXPECT_TRUE(CompareMatrices(G, C, 1e-15));
}

TEST(CholeskyTest, InverseFromFactorMatchesSolve) {
  // n = 300 exercises the recursive blocks (base block 64) with odd splits.
  const int n = 301;
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd A = B * B.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd L = A;
  ASSERT_EQ(CholeskyWithJitter(JitterOptions(), &L), 0.0);
  InvertFromCholeskyInPlace(L);
  const Eigen::MatrixXd expected = A.llt().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd got = L.selfadjointView<Eigen::Lower>();
  EXPECT_TRUE(CompareMatrices(got, expected, 1e-13));
}

// The recursive factorisation and inversion against Eigen's, and bit for bit the same on
// one or two threads (fixed block partition), at a size with several recursion levels.
TEST(CholeskyTest, RecursiveFactorisationMatchesEigenOnAnyThreadCount) {
  const int n = 717;
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd A = B * B.transpose() / n + Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd L1 = A, L2 = A;
  ASSERT_TRUE(CholeskyInPlace(L1, 1));
  ASSERT_TRUE(CholeskyInPlace(L2, 2));
  const Eigen::MatrixXd expected = A.llt().matrixL();
  const Eigen::MatrixXd got1 = L1.triangularView<Eigen::Lower>();
  const Eigen::MatrixXd got2 = L2.triangularView<Eigen::Lower>();
  EXPECT_TRUE(CompareMatrices(got1, expected, 1e-12));
  EXPECT_TRUE(CompareMatrices(got1, got2, 0.0));
  Eigen::MatrixXd L3 = L1, L4 = L1;
  InvertFromCholeskyInPlace(L1, 1);
  InvertFromCholeskyInPlace(L2, 2);
  const Eigen::MatrixXd inv1 = L1.selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd inv2 = L2.selfadjointView<Eigen::Lower>();
  EXPECT_TRUE(CompareMatrices(inv1, inv2, 0.0));
  // With the caller's scratch (filled with NaN, reused across thread counts): same bits.
  Eigen::VectorXd work = Eigen::VectorXd::Constant(7, std::nan(""));
  InvertFromCholeskyInPlace(L3, 2, &work);
  EXPECT_GE(work.size(), n * n / 4);
  work.setConstant(std::nan(""));
  InvertFromCholeskyInPlace(L4, 1, &work);
  EXPECT_TRUE(CompareMatrices(Eigen::MatrixXd(L3.selfadjointView<Eigen::Lower>()), inv1, 0.0));
  EXPECT_TRUE(CompareMatrices(Eigen::MatrixXd(L4.selfadjointView<Eigen::Lower>()), inv1, 0.0));
  EXPECT_TRUE(CompareMatrices(inv1 * A, Eigen::MatrixXd::Identity(n, n), 1e-11));
  // Not positive definite: reported, not NaN.
  Eigen::MatrixXd N = -Eigen::MatrixXd::Identity(300, 300);
  EXPECT_FALSE(CholeskyInPlace(N, 2));
}

// All instruction sets of the dense kernels (cholesky.h, DenseIsa): each against Eigen's
// LLT and the inverse identity, each bit for bit the same on one or two threads, and all
// within round-off of each other (FMA and wider partial sums change the last bits).
// Those the CPU (or the build) lacks are skipped.
TEST(CholeskyTest, DenseIsasAgree) {
  const DenseIsa initial = ActiveDenseIsa();
  const int n = 523;
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd A = B * B.transpose() / n + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd expected = A.llt().matrixL();
  std::vector<Eigen::MatrixXd> factors, inverses;
  for (DenseIsa isa : {DenseIsa::kGeneric, DenseIsa::kAvx2, DenseIsa::kAvx512}) {
    if (!SetDenseIsa(isa)) {
      EXPECT_FALSE(DenseIsaAvailable(isa));
      continue;
    }
    SCOPED_TRACE(DenseIsaName(isa));
    EXPECT_EQ(ActiveDenseIsa(), isa);
    Eigen::MatrixXd L1 = A, L2 = A;
    ASSERT_TRUE(CholeskyInPlace(L1, 1));
    ASSERT_TRUE(CholeskyInPlace(L2, 2));
    const Eigen::MatrixXd got = L1.triangularView<Eigen::Lower>();
    EXPECT_TRUE(CompareMatrices(got, expected, 1e-12));
    EXPECT_TRUE(CompareMatrices(got, Eigen::MatrixXd(L2.triangularView<Eigen::Lower>()), 0.0));
    factors.push_back(got);
    InvertFromCholeskyInPlace(L1, 1);
    InvertFromCholeskyInPlace(L2, 2);
    const Eigen::MatrixXd inv = L1.selfadjointView<Eigen::Lower>();
    EXPECT_TRUE(CompareMatrices(inv, Eigen::MatrixXd(L2.selfadjointView<Eigen::Lower>()), 0.0));
    EXPECT_TRUE(CompareMatrices(inv * A, Eigen::MatrixXd::Identity(n, n), 1e-12));
    inverses.push_back(inv);
    Eigen::MatrixXd N = -Eigen::MatrixXd::Identity(300, 300);
    EXPECT_FALSE(CholeskyInPlace(N, 2));
  }
  for (size_t k = 1; k < factors.size(); ++k) {
    // |L| and |A^-1| are O(1) here (A = B B^T / n + I, eigenvalues in [1, ~5]).
    EXPECT_TRUE(CompareMatrices(factors[0], factors[k], 1e-13));
    EXPECT_TRUE(CompareMatrices(inverses[0], inverses[k], 1e-13));
  }
  ASSERT_TRUE(SetDenseIsa(initial));
}

// The dense kernels give the same bits wherever the caller's buffer starts (offsets of
// 0..7 doubles: 16-, 32-, 64-byte aligned or not), for every ISA; this is
// what makes the factorisations reproducible run to run and on any thread count.
TEST(CholeskyTest, DenseKernelsIndependentOfAlignment) {
  const int n = 301, p = 3;
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd A = B * B.transpose() / n + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(n, p);
  const Eigen::VectorXd alpha = Eigen::VectorXd::Random(n);
  const double il2[p] = {1.5, 0.7, 2.0};
  const DenseIsa initial = ActiveDenseIsa();
  for (DenseIsa isa : {DenseIsa::kGeneric, DenseIsa::kAvx2, DenseIsa::kAvx512}) {
    if (!SetDenseIsa(isa)) continue;
    SCOPED_TRACE(DenseIsaName(isa));
    const DenseKernels& kernels = ActiveDenseKernels();
    Eigen::MatrixXd ref_l, ref_inv, ref_k[2];
    double ref_quadratic = 0.0;
    Eigen::VectorXd ref_g[2];
    for (int offset = 0; offset < 8; ++offset) {
      std::vector<double> buffer(offset + n * n), xbuf(offset + n * p);
      Eigen::Map<Eigen::MatrixXd> M(buffer.data() + offset, n, n);
      Eigen::Map<Eigen::MatrixXd> Xm(xbuf.data() + offset, n, p);
      Xm = X;
      M = A;
      ASSERT_TRUE(kernels.cholesky_lower(M.data(), n, n, 1));
      const Eigen::MatrixXd l = M.triangularView<Eigen::Lower>();
      kernels.invert_from_cholesky_lower(M.data(), n, n, 2, nullptr);
      const Eigen::MatrixXd inv = M.triangularView<Eigen::Lower>();
      std::vector<double> abuf(offset + n);
      Eigen::Map<Eigen::VectorXd> am(abuf.data() + offset, n);
      am = alpha;
      const double quadratic = kernels.symmetric_quadratic_form(M.data(), n, n, am.data());
      const Eigen::MatrixXd inv_full = inv.selfadjointView<Eigen::Lower>();
      EXPECT_NEAR(quadratic, alpha.dot(inv_full * alpha), 1e-12 * std::abs(quadratic));
      Eigen::MatrixXd k[2];
      Eigen::VectorXd g[2];
      for (int type = 0; type < 2; ++type) {
        M.setZero();
        kernels.gram_lower(type, Xm.data(), n, n, p, il2, 1.3, M.data(), n);
        k[type] = M;
        g[type] = Eigen::VectorXd::Zero(p + 1);
        M = inv;
        kernels.accumulate_lml_gradient(type, Xm.data(), n, n, p, il2, 1.3, M.data(), n, alpha.data(),
                                        &g[type][p], g[type].data());
      }
      if (offset == 0) {
        ref_l = l;
        ref_inv = inv;
        ref_quadratic = quadratic;
        for (int type = 0; type < 2; ++type) ref_k[type] = k[type], ref_g[type] = g[type];
        continue;
      }
      SCOPED_TRACE("offset " + std::to_string(offset));
      EXPECT_TRUE(CompareMatrices(l, ref_l, 0.0));
      EXPECT_TRUE(CompareMatrices(inv, ref_inv, 0.0));
      EXPECT_EQ(quadratic, ref_quadratic);
      for (int type = 0; type < 2; ++type) {
        EXPECT_TRUE(CompareMatrices(k[type], ref_k[type], 0.0));
        EXPECT_TRUE(CompareMatrices(g[type], ref_g[type], 0.0));
      }
    }
  }
  ASSERT_TRUE(SetDenseIsa(initial));
}

TEST(CholeskyTest, AppendMatchesBatch) {
  const int n = 40;
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd A = B * B.transpose() + Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(CholeskyAppend(k, A.col(k).head(k), A(k, k), &L));
  }
  const Eigen::MatrixXd expected = A.llt().matrixL();
  const Eigen::MatrixXd got = L.triangularView<Eigen::Lower>();
  EXPECT_TRUE(CompareMatrices(got, expected, 1e-12));
  // A singular border (a duplicate row) is refused, not turned into NaN.
  Eigen::MatrixXd S = Eigen::MatrixXd::Ones(2, 2);
  Eigen::MatrixXd LS = Eigen::MatrixXd::Zero(2, 2);
  ASSERT_TRUE(CholeskyAppend(0, Eigen::VectorXd(0), 1.0, &LS));
  EXPECT_FALSE(CholeskyAppend(1, S.col(1).head(1), 1.0, &LS));
}

TEST(CholeskyTest, JitterEscalatesThenFailsClearly) {
  // Rank-one PSD matrix: not positive definite, fixed by a tiny jitter.
  Eigen::MatrixXd A = Eigen::MatrixXd::Ones(50, 50);
  const double jitter = CholeskyWithJitter(JitterOptions(), &A);
  EXPECT_GT(jitter, 0.0);
  EXPECT_LE(jitter, 1e-6);
  // Indefinite: no jitter up to 1e-6 of the mean diagonal helps, a clear error follows.
  Eigen::MatrixXd I = Eigen::MatrixXd::Identity(3, 3);
  I(2, 2) = -1.0;
  try {
    CholeskyWithJitter(JitterOptions(), &I);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5 jitter tries"), std::string::npos) << e.what();
  }
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(3, 3);
  N(1, 0) = N(0, 1) = std::nan("");
  EXPECT_THROW(CholeskyWithJitter(JitterOptions(), &N), NumericalError);
}

}  // namespace
}  // namespace softdob::learning
