#ifndef SOFTDOB_ESTIMATION_GAINS_IO_H_
#define SOFTDOB_ESTIMATION_GAINS_IO_H_

// The gains file: a GainScheduleParams (gain_schedule.h) as YAML, SI units. Written by
// softdob_tune, read by softdob_estimate --gains=FILE. Example (the paper's eq. (12)):
//
//   gamma0: 10              # 1/s, > 0
//   pole: 10                # 1/s, > 0: the third-order filter of q
//   desensitize: {enabled: true, weight: 10}                    # s^2/m, >= 0
//   dynamic_force: {enabled: false, force_scale: 0.1}           # N, > 0
//   quiet_input: {enabled: false, input_pole: 1, input_scale: 0.01, raise: 1}
//                           # 1/s > 0; units of u > 0; dimensionless >= 0
//   motion_boost: {enabled: false, velocity_scale: 0.01, boost: 1}
//                           # m/s > 0; dimensionless >= 0 (uses quiet_input's input_pole
//                           # and input_scale, also when quiet_input is off)
//
// Only gamma0 is required; missing fields keep GainScheduleParams' defaults, a missing
// section is off. Errors throw InputError naming file, line and field: missing file, YAML
// syntax, wrong type, out-of-range value, unknown key (a typo must not silently fall back to
// a default).

#include <string>

#include "estimation/gain_schedule.h"

namespace softdob {

GainScheduleParams ReadGainsFile(const std::string& path);
// Parses YAML text; `name` stands for the file name in error messages.
GainScheduleParams ParseGains(const std::string& yaml, const std::string& name);
// YAML text that ParseGains reads back exactly (17 significant digits).
std::string FormatGains(const GainScheduleParams& params);
// Atomic write (temporary file + rename). Throws InputError when it cannot be written.
void WriteGainsFile(const std::string& path, const GainScheduleParams& params);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_GAINS_IO_H_
