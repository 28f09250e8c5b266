#ifndef SOFTDOB_PROBLEMS_INTERNAL_GNUPLOT_H_
#define SOFTDOB_PROBLEMS_INTERNAL_GNUPLOT_H_

// PNG plots through gnuplot, when it is installed (gnuplot-nox). Plots are a convenience:
// their absence never fails a job; RunGnuplot says whether the PNG was written.

#include <string>

namespace softdob {

bool GnuplotAvailable();

// Writes `script` next to `png_path` (same name, .gp) and runs gnuplot on it. The script
// should `set output` to png_path itself (use GnuplotHeader). Returns true when the PNG
// exists afterwards.
bool RunGnuplot(const std::string& png_path, const std::string& script);

// "set terminal pngcairo|png size W,H; set output 'PATH'; set grid" for the best terminal.
std::string GnuplotHeader(const std::string& png_path, int width = 1000, int height = 700);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_INTERNAL_GNUPLOT_H_
