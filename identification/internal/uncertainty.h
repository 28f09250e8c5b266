#ifndef SOFTDOB_IDENTIFICATION_INTERNAL_UNCERTAINTY_H_
#define SOFTDOB_IDENTIFICATION_INTERNAL_UNCERTAINTY_H_
// The information and the sandwich "meat" of a fitted stage (identify.h, Uncertainty),
// internal to identification/.
#include <ceres/ceres.h>

#include <vector>

#include <Eigen/Core>

namespace softdob::internal {

// Thrown (as InputError) when a problem cannot be evaluated after its solve.
inline constexpr char kEvaluationFailed[] =
    "the residuals could not be evaluated at the fitted parameters (a simulated transient "
    "diverged or went non-finite): with --full_dynamics raise --substeps or shorten "
    "--transient_window";

// At the current parameters, over the residual blocks `blocks` (without loss), with
// J = d r / d(interest, nuisance) and H = J^T J:
//   information S = H_pp - H_ps H_ss^-1 H_sp  (np x np; the nuisance eliminated), and
//   meat        M = c sum_g x_g x_g^T,  x_g = g_p,g - H_ps H_ss^-1 g_s,g,  g_g = J_g^T r_g,
// the sum over the groups g of blocks (group[b] in 0..num_groups-1 for blocks[b]):
// residuals correlated within a group, independent between. x_g is the score of group g
// for the interest parameters with the nuisance profiled out (at an exact optimum g_s,g is
// zero for a nuisance block that only group g touches). c = G / (G - 1) for G groups with
// any residual corrects the leverage of each group's own fit: with white residuals
// E[sum_g x_g x_g^T] = s^2 (S - sum_g S_g S^-1 S_g), s^2 S (1 - 1/G) for groups of equal
// information S_g = S / G. Without nuisance blocks, H_ss is empty. With G < 2 the meat is
// NaN. Throws InputError(kEvaluationFailed) when the problem cannot be evaluated.
struct InformationAndMeat {
  Eigen::MatrixXd information;  // S
  Eigen::MatrixXd meat;         // M
  int groups = 0;               // G
};
InformationAndMeat CalcInformationAndMeat(ceres::Problem* problem,
                                          const std::vector<double*>& interest, int np,
                                          const std::vector<double*>& nuisance,
                                          const std::vector<ceres::ResidualBlockId>& blocks,
                                          const std::vector<int>& group, int num_groups);

}  // namespace softdob::internal

#endif  // SOFTDOB_IDENTIFICATION_INTERNAL_UNCERTAINTY_H_
