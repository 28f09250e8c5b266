#ifndef SOFTDOB_LEARNING_CHOLESKY_H_
#define SOFTDOB_LEARNING_CHOLESKY_H_

#include <Eigen/Core>
#include <string>

namespace softdob::learning {

// Jitter escalation for kernel matrices that are positive definite in exact arithmetic but
// not in floating point (duplicate inputs with tiny noise, long length scales). Try 0 first,
// then jitter_k = initial_relative * mean(diag A) * growth^k, k = 0..max_tries-1.
struct JitterOptions {
  double initial_relative = 1e-10;
  double growth = 10.0;
  int max_tries = 5;  // so the largest jitter is 1e-6 of the mean diagonal by default

  bool IsValid(std::string* error) const;
};

// Factorises A + jitter I = L L^T in place: on return the lower triangle of *A holds L;
// the strict upper triangle is left as it was (the original A), the caller must not read it
// as part of L. Reads only the lower triangle and the diagonal; *A must be square and
// symmetric. Returns the jitter added (0 when none was needed).
// Throws NumericalError when A is not positive definite even with the largest jitter, or
// when A holds a non-finite value; the message gives the size, mean diagonal and jitter.
// threads >= 2 runs the recursive blocked factorisation on two threads; the block
// partition does not depend on threads, so the result is bit for bit the same.
double CholeskyWithJitter(const JitterOptions& options, Eigen::MatrixXd* A, int threads = 1);

// Given the lower Cholesky factor L (n x n, lower triangle of *L read) of A = L L^T, writes
// A^-1 into the lower triangle of *L (in place, no explicit inversion of A: L^-1 by a
// recursive triangular inversion, then L^-T L^-1, about n^3 flops in total instead of the
// 7/3 n^3 of llt.solve(I)). The strict upper triangle of *L is not read and not written.
// threads as for CholeskyWithJitter (same result for any value). work (optional): scratch
// of about n^2 / 4 doubles (resized when too small, kept by the caller for the next call:
// without it every call touches that much fresh memory, and page faults are expensive on
// some VMs); the result does not depend on it.
void InvertFromCholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> L, int threads = 1,
                               Eigen::VectorXd* work = nullptr);

// Recursive blocked lower Cholesky in place (lower triangle read and written), the two
// halves of every block update on two threads when threads >= 2. Returns false when A is
// not numerically positive definite (the lower triangle is then partly overwritten).
bool CholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> A, int threads = 1);

// The instruction set of the O(n^3) kernels above (CholeskyInPlace, hence
// CholeskyWithJitter, and InvertFromCholeskyInPlace) and of the O(n^2 p) Gram and gradient
// loops (dense_kernels.h): kAvx2 / kAvx512 run them from a translation unit compiled with
// -mavx2 -mfma / -mavx512f -mavx512dq (each with its own copy of Eigen, see
// dense_kernels_avx2.cc), chosen at run time when the CPU reports AVX2 and FMA / AVX-512 F
// and DQ; kGeneric is the build's baseline (SSE2 on x86-64). The default is the best
// available one; the environment variable SOFTDOB_DENSE_ISA=generic (or avx2, avx512)
// selects another available one. They differ in round-off only (FMA, wider partial sums),
// ~1e-16 relative per operation; each is deterministic and independent of threads.
enum class DenseIsa { kGeneric, kAvx2, kAvx512 };
bool DenseIsaAvailable(DenseIsa isa);
DenseIsa ActiveDenseIsa();
// Selects the instruction set for all later calls (tests, benchmarks); false, leaving the
// selection unchanged, when it is not available. Not to be called while a factorisation
// runs on another thread.
bool SetDenseIsa(DenseIsa isa);
std::string DenseIsaName(DenseIsa isa);  // "generic", "avx2", "avx512"

// Bordered Cholesky append, O(n^2): given L (lower, top-left n x n block of *L, capacity
// rows/cols >= n + 1), the new column b = A(0..n-1, n) and the new diagonal a = A(n, n),
// writes row n of the factor of the (n+1) x (n+1) matrix:
//   l = L^-1 b,  L(n, 0..n-1) = l^T,  L(n, n) = sqrt(a - l^T l).
// Returns false (and writes nothing) when a - l^T l <= tiny * a, i.e. the enlarged matrix is
// numerically singular; the caller then refactorises with jitter.
bool CholeskyAppend(int n, const Eigen::VectorXd& b, double a, Eigen::MatrixXd* L);

// Rank-one update of a Cholesky factor: given lower L (top-left m x m of *L, m = x.size())
// with A = L L^T, overwrites it with the factor of A + x x^T, O(m^2), by Givens-like
// column sweeps (always succeeds: A + x x^T is positive definite when A is).
void CholeskyRankOneUpdate(Eigen::VectorXd x, Eigen::MatrixXd* L);

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_CHOLESKY_H_
