#ifndef SOFTDOB_PROBLEMS_MODEL_IO_H_
#define SOFTDOB_PROBLEMS_MODEL_IO_H_

// The model file: YAML, SI units (m, kg, s, N, Pa). Example (data/models/*.yaml):
//
//   name: paper_simulation
//   segments:                        # base to tip
//     - {rest_length: 0.1, radius: 0.1, mass: 0.1, elongation: false}
//   stiffness: {diagonal: [3, 3]}    # N/m; or {scalar: 3}, or {matrix: [[..], ..]}
//   damping: {diagonal: [3, 3]}      # N s/m; same forms
//   gravity: [0, 0, 9.81]            # m/s^2 in the base frame S_0 (+z: hanging arm)
//   actuation:
//     model: paired_torques          # or: chambers
//     moment_slope: 1.80682e-6       # chambers only: bending moment per pressure, N m/Pa
//     gains: [1, 1, 1, 1]            # chambers only, optional: one per chamber
//   quadrature_points: 6             # optional; default: chosen by a convergence test
//
// A segment's coordinates are (dx, dy) or, with elongation: true, (dx, dy, dL), so K and D
// are nq x nq with nq = sum of the segments' coordinate counts.
// Errors (throw InputError naming file, line and field): missing file, YAML syntax,
// missing required field, wrong type, wrong size ("expected N, got M"), non-positive
// length, radius, mass or damping. Unknown keys are reported with LOG(WARNING).

#include <string>

#include "problems/robot_model.h"

namespace softdob {

Model ReadModelFile(const std::string& path);
// Parses YAML text; `name` is used in error messages in place of a file name.
Model ParseModel(const std::string& yaml, const std::string& name);
std::string FormatModel(const Model& model);
// Atomic write (temporary file + rename).
void WriteModelFile(const std::string& path, const Model& model);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_MODEL_IO_H_
