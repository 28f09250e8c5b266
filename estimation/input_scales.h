#ifndef SOFTDOB_ESTIMATION_INPUT_SCALES_H_
#define SOFTDOB_ESTIMATION_INPUT_SCALES_H_

// Scales of the input u taken from the data (issue 22), so that every default on u fits
// the arm whatever its unit: Pa for a chamber arm (ranges of 1e4-1e5), N m for a torque
// arm (ranges of 0.01-1). Used by softdob_estimate (--calibration_u_tolerance) and
// softdob_learn_psi (--u_tol, --gp_u_scale): a flag of 0 means "from the data".
//
//   const softdob::InputScale s = softdob::CalcInputScale(log.u);
//   double tol = softdob::ResolveHoldTolerance(flag_value, s, "--u_tol");

#include <Eigen/Core>
#include <string>

namespace softdob {

// Over a log's u (rows x nu):
struct InputScale {
  double range = 0.0;     // largest max - min of a u coordinate [units of u]
  double noise_sd = 0.0;  // largest white-noise sd of a u coordinate (EstimateWhiteNoiseSd,
                          // the MAD of second differences: 0 for a commanded step program,
                          // the sensor's noise for a measured input); 0 below 3 rows
  int coordinates = 0;    // nu
};
InputScale CalcInputScale(const Eigen::MatrixXd& u);

// A hold ("u constant") tolerates |u - u_start| up to
//     tol = max(kHoldRelativeTolerance range, kHoldNoiseFactor noise_sd)   [units of u],
// 1e-3 of the input's range (100 Pa on a 1e5 Pa arm, 1e-4 N m on a 0.1 N m torque arm),
// or 8 noise sd for a measured input (the difference of two noisy samples exceeds it with
// probability 1.5e-8). 0 when u is constant and noiseless (then any change ends a hold).
constexpr double kHoldRelativeTolerance = 1e-3;
constexpr double kHoldNoiseFactor = 8.0;
double HoldToleranceFromData(const InputScale& scale);

// A tolerance flag's value: `given` > 0 is used as is, 0 is HoldToleranceFromData.
// Throws InputError naming `flag` when given is negative or not finite.
double ResolveHoldTolerance(double given, const InputScale& scale, const std::string& flag);

// A warning when a hold tolerance swallows the input (tol >= range > 0: the whole log is
// one hold, the way --calibration_u_tolerance=1 merged a torque arm's calibration log);
// empty otherwise. `what` names the flag and file for the message.
std::string HoldToleranceWarning(double tolerance, const InputScale& scale, const std::string& what);

// The GP's u scale from the data: 1 / range (1 when u is constant), so that the GP's
// inputs u_scale u are O(1) for Pa and N m alike.
double GpUScaleFromData(const InputScale& scale);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_INPUT_SCALES_H_
