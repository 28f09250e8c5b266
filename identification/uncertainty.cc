#include "identification/internal/uncertainty.h"

#include <glog/logging.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <limits>

#include "problems/errors.h"

namespace softdob::internal {

namespace {

// J of the evaluation (rows in block order, columns interest then nuisance).
Eigen::SparseMatrix<double> ToSparse(const ceres::CRSMatrix& crs) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(crs.values.size());
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      trip.emplace_back(r, crs.cols[k], crs.values[k]);
    }
  }
  Eigen::SparseMatrix<double> j(crs.num_rows, crs.num_cols);
  j.setFromTriplets(trip.begin(), trip.end());
  return j;
}

// R (rows x num_groups): R(row, group of the row's block) = r[row]; G_scores = J^T R.
Eigen::SparseMatrix<double> GroupedResiduals(ceres::Problem* problem,
                                             const std::vector<ceres::ResidualBlockId>& blocks,
                                             const std::vector<int>& group, int num_groups,
                                             const std::vector<double>& r, int* active) {
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<bool> used(num_groups, false);
  int row = 0;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const int n = problem->GetCostFunctionForResidualBlock(blocks[b])->num_residuals();
    CHECK(group[b] >= 0 && group[b] < num_groups) << "block " << b << ": group " << group[b];
    for (int i = 0; i < n; ++i, ++row) trip.emplace_back(row, group[b], r[row]);
    used[group[b]] = used[group[b]] || n > 0;
  }
  CHECK_EQ(row, static_cast<int>(r.size()));
  *active = static_cast<int>(std::count(used.begin(), used.end(), true));
  Eigen::SparseMatrix<double> rg(row, num_groups);
  rg.setFromTriplets(trip.begin(), trip.end());
  return rg;
}

}  // namespace

InformationAndMeat CalcInformationAndMeat(ceres::Problem* problem,
                                          const std::vector<double*>& interest, int np,
                                          const std::vector<double*>& nuisance,
                                          const std::vector<ceres::ResidualBlockId>& blocks,
                                          const std::vector<int>& group, int num_groups) {
  const bool want_meat = !group.empty();
  if (want_meat) CHECK_EQ(group.size(), blocks.size());
  // The loss (if any) as Ceres applies it to J and r (its corrector), for both the
  // information and the meat.
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = interest;
  eo.parameter_blocks.insert(eo.parameter_blocks.end(), nuisance.begin(), nuisance.end());
  eo.residual_blocks = blocks;
  std::vector<double> r;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(eo, nullptr, want_meat ? &r : nullptr, nullptr, &crs)) {
    throw InputError("", 0, "", kEvaluationFailed);
  }
  const Eigen::SparseMatrix<double> j = ToSparse(crs);
  const Eigen::SparseMatrix<double> h = Eigen::SparseMatrix<double>(j.transpose() * j);
  const int ns = crs.num_cols - np;
  // S = H_pp - H_ps H_ss^-1 H_sp
  InformationAndMeat out;
  Eigen::MatrixXd s = Eigen::MatrixXd(h.topLeftCorner(np, np));
  Eigen::MatrixXd hsp;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  if (ns > 0) {
    ldlt.compute(h.bottomRightCorner(ns, ns));
    CHECK(ldlt.info() == Eigen::Success) << "nuisance information not factorisable";
    hsp = Eigen::MatrixXd(h.bottomLeftCorner(ns, np));
    s -= hsp.transpose() * ldlt.solve(hsp);
  }
  out.information = 0.5 * (s + s.transpose());
  out.meat = Eigen::MatrixXd::Constant(np, np, std::numeric_limits<double>::quiet_NaN());
  if (!want_meat) return out;
  // x_g = g_p,g - H_ps H_ss^-1 g_s,g with g_g = J_g^T r_g
  const Eigen::MatrixXd scores =
      Eigen::MatrixXd(j.transpose() * GroupedResiduals(problem, blocks, group, num_groups, r,
                                                       &out.groups));
  Eigen::MatrixXd x = scores.topRows(np);
  if (ns > 0) x -= hsp.transpose() * ldlt.solve(Eigen::MatrixXd(scores.bottomRows(ns)));
  if (out.groups >= 2) {
    // M = G / (G - 1) sum_g x_g x_g^T
    out.meat = (static_cast<double>(out.groups) / (out.groups - 1)) * (x * x.transpose());
  }
  return out;
}

}  // namespace softdob::internal
