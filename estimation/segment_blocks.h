#ifndef SOFTDOB_ESTIMATION_SEGMENT_BLOCKS_H_
#define SOFTDOB_ESTIMATION_SEGMENT_BLOCKS_H_

// Products and solves with the model's K and D that exploit their structure, so that an
// observer step costs O(n) for the usual block-diagonal (per segment) matrices and stays
// correct for full ones (O(nq^2) then). Used by the observers; allocation-free after
// construction.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "problems/robot_model.h"

namespace softdob {

// A symmetric nq x nq matrix, stored as per-segment diagonal blocks when every entry
// outside them is exactly zero, else dense.
class SegmentBlockMatrix {
 public:
  // `factorize`: also keep a Cholesky factor for Solve (CHECKs positive definiteness;
  // models are validated before, see ValidateModel).
  SegmentBlockMatrix(const Model& model, const Eigen::MatrixXd& m, bool factorize);
  bool block_diagonal() const { return block_diagonal_; }
  // y = M x (y must not alias x).
  void Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const;
  // x <- M^-1 x, through the Cholesky factor(s).
  void SolveInPlace(Eigen::VectorXd* x) const;

 private:
  bool block_diagonal_ = false;
  std::vector<int> offsets_, sizes_;
  std::vector<Eigen::MatrixXd> blocks_;
  std::vector<Eigen::MatrixXd> lower_;  // Cholesky factors L of the blocks
  Eigen::MatrixXd dense_;
  Eigen::LLT<Eigen::MatrixXd> dense_llt_;
};

// y = A x for the model's input matrix A (nq x nu). Both input models are block diagonal
// per segment (segment i's inputs act on segment i's coordinates only, robot_model.h), so
// the product costs O(n); other input models would use the dense product.
void MultiplyActuation(const Model& model, const Eigen::MatrixXd& A, const Eigen::VectorXd& u,
                       Eigen::VectorXd* y);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_SEGMENT_BLOCKS_H_
