#include "estimation/input_scales.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "estimation/algorithm1.h"  // EstimateWhiteNoiseSd
#include "problems/errors.h"

namespace softdob {

InputScale CalcInputScale(const Eigen::MatrixXd& u) {
  InputScale s;
  s.coordinates = static_cast<int>(u.cols());
  if (u.rows() == 0) return s;
  for (Eigen::Index j = 0; j < u.cols(); ++j) {
    s.range = std::max(s.range, u.col(j).maxCoeff() - u.col(j).minCoeff());
  }
  if (u.rows() >= 3) {
    for (double sd : EstimateWhiteNoiseSd(u)) s.noise_sd = std::max(s.noise_sd, sd);
  }
  return s;
}

double HoldToleranceFromData(const InputScale& scale) {
  return std::max(kHoldRelativeTolerance * scale.range, kHoldNoiseFactor * scale.noise_sd);
}

double ResolveHoldTolerance(double given, const InputScale& scale, const std::string& flag) {
  if (!(given >= 0.0) || !std::isfinite(given)) {
    std::ostringstream m;
    m << "must be >= 0 (0: from the data), got " << given;
    throw InputError("", 0, flag, m.str());
  }
  return given > 0.0 ? given : HoldToleranceFromData(scale);
}

std::string HoldToleranceWarning(double tolerance, const InputScale& scale, const std::string& what) {
  if (!(scale.range > 0.0) || tolerance < scale.range) return "";
  std::ostringstream m;
  m << what << ": the u tolerance " << tolerance << " is at least the range of u over the log ("
    << scale.range << " in its unit): the whole log is one hold. Omit the flag (0: "
    << kHoldRelativeTolerance << " x the range, here " << HoldToleranceFromData(scale)
    << ") or give a tolerance in u's unit (N m for torques, Pa for pressures)";
  return m.str();
}

double GpUScaleFromData(const InputScale& scale) {
  return scale.range > 0.0 ? 1.0 / scale.range : 1.0;
}

}  // namespace softdob
