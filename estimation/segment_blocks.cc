#include "estimation/segment_blocks.h"

#include <glog/logging.h>

namespace softdob {

SegmentBlockMatrix::SegmentBlockMatrix(const Model& model, const Eigen::MatrixXd& m,
                                       bool factorize) {
  const int nq = model.nq();
  CHECK(m.rows() == nq && m.cols() == nq)
      << "expected " << nq << "x" << nq << ", got " << m.rows() << "x" << m.cols();
  Eigen::MatrixXd outside = m;
  for (int i = 0; i < model.num_segments(); ++i) {
    outside.block(model.offset(i), model.offset(i), model.dofs(i), model.dofs(i)).setZero();
  }
  block_diagonal_ = outside.cwiseAbs().maxCoeff() == 0.0;
  if (block_diagonal_) {
    for (int i = 0; i < model.num_segments(); ++i) {
      const int o = model.offset(i), c = model.dofs(i);
      offsets_.push_back(o);
      sizes_.push_back(c);
      blocks_.push_back(m.block(o, o, c, c));
      if (factorize) {
        Eigen::LLT<Eigen::MatrixXd> llt(blocks_.back());
        CHECK(llt.info() == Eigen::Success) << "matrix block " << i << " not positive definite";
        lower_.push_back(llt.matrixL());
      }
    }
  } else {
    dense_ = m;
    if (factorize) {
      dense_llt_.compute(m);
      CHECK(dense_llt_.info() == Eigen::Success) << "matrix not positive definite";
    }
  }
}

void SegmentBlockMatrix::Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const {
  if (!block_diagonal_) {
    y->noalias() = dense_ * x;
    return;
  }
  y->resize(x.size());
  for (size_t i = 0; i < blocks_.size(); ++i) {
    y->segment(offsets_[i], sizes_[i]).noalias() = blocks_[i] * x.segment(offsets_[i], sizes_[i]);
  }
}

void SegmentBlockMatrix::SolveInPlace(Eigen::VectorXd* x) const {
  if (!block_diagonal_) {
    CHECK(dense_llt_.rows() > 0) << "SolveInPlace: matrix was not factorized";
    dense_llt_.solveInPlace(*x);
    return;
  }
  CHECK_EQ(lower_.size(), blocks_.size()) << "SolveInPlace: matrix was not factorized";
  for (size_t i = 0; i < lower_.size(); ++i) {
    auto seg = x->segment(offsets_[i], sizes_[i]);
    // M_i = L L^T: solve L y = x, then L^T z = y.
    lower_[i].triangularView<Eigen::Lower>().solveInPlace(seg);
    lower_[i].triangularView<Eigen::Lower>().transpose().solveInPlace(seg);
  }
}

void MultiplyActuation(const Model& model, const Eigen::MatrixXd& A, const Eigen::VectorXd& u,
                       Eigen::VectorXd* y) {
  const bool block = model.input_model == InputModel::kPairedTorques ||
                     model.input_model == InputModel::kChambers;
  if (!block) {
    y->noalias() = A * u;
    return;
  }
  y->resize(model.nq());
  const int ips = model.inputs_per_segment();
  for (int i = 0; i < model.num_segments(); ++i) {
    const int o = model.offset(i), c = model.dofs(i);
    y->segment(o, c).noalias() = A.block(o, ips * i, c, ips) * u.segment(ips * i, ips);
  }
}

}  // namespace softdob
