#ifndef SOFTDOB_LEARNING_GP_IO_H_
#define SOFTDOB_LEARNING_GP_IO_H_

#include <string>
#include <vector>

#include "learning/multi_output_gp.h"

namespace softdob::learning {

// Model file (YAML, format "softdob-gp", version 1):
//   format, version, kind (exact | sparse), input_dim, output_dim, num_samples,
//   kernel (se | matern52), mean (zero | constant | linear), num_inducing, inducing_seed,
//   jitter {initial_relative, growth, max_tries}, fit {restarts, seed, ...},
//   outputs: one map per output with the hyperparameters in decimal
//     (log_signal_variance, log_length_scales [p], log_noise_variance; 17 significant
//     digits, which round-trip doubles exactly), jitter, log_marginal_likelihood, and the
//     arrays of the conditioned state (ExactGp::State / SparseGp::State) as
//     {rows, cols, data}, data a YAML !!binary (base64) of the IEEE-754 float64 values in
//     column-major order, little-endian (byte_order: little).
// Storing the factorised state (not only the data) is what makes the loaded model's
// predictions identical bit for bit to the saved one's, also after online appends.
// An exact model stores its N x N Cholesky factor (8 N^2 bytes before base64): use the
// sparse model for large N.

// What the GP's input x means, recorded by whoever built it so that a user of the file
// cannot feed it another input (issue 19). learning/ gives it no meaning; the estimation
// module writes kind "q", "qu" or "u" (GpInput) and x = scale o (its raw q / u input).
// In the file (optional; absent in files written before it): `input: {kind: u, scale: [..]}`,
// scale in decimal (17 significant digits), input_dim values.
struct GpInputRecord {
  std::string kind;           // empty: not recorded
  std::vector<double> scale;  // input_dim values when kind is not empty
  bool recorded() const { return !kind.empty(); }
};

// Writes the model through a temporary file and a rename. Throws DataError when the file
// cannot be written. CHECKs gp.conditioned(), and that a recorded input has input_dim
// scales.
void SaveGp(const MultiOutputGp& gp, const std::string& path, const GpInputRecord& input = {});

// Reads a model. Throws DataError naming the file (and the field) when it is missing,
// unreadable, of another format/version, inconsistent, or when expected_input_dim /
// expected_output_dim (>= 0) differ from the file's ("saved for input dimension 3,
// expected 6").
// input (may be null) receives the file's input record (kind empty when it has none).
MultiOutputGp LoadGp(const std::string& path, int expected_input_dim = -1, int expected_output_dim = -1,
                     GpInputRecord* input = nullptr);

// The same from the file's text already in memory; `path` only names the source in errors.
// LoadGp reads the file and calls this (the GP fuzz target calls it directly).
MultiOutputGp ParseGp(const std::string& text, const std::string& path, int expected_input_dim = -1,
                      int expected_output_dim = -1, GpInputRecord* input = nullptr);

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_GP_IO_H_
