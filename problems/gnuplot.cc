#include "problems/internal/gnuplot.h"

#include <glog/logging.h>

#include <cstdlib>
#include <filesystem>

#include "problems/csv_table.h"

namespace softdob {

bool GnuplotAvailable() {
  static const bool available = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
  return available;
}

std::string GnuplotHeader(const std::string& png_path, int width, int height) {
  static const bool cairo =
      GnuplotAvailable() &&
      std::system("gnuplot -e \"set terminal\" 2>&1 | grep -q pngcairo") == 0;
  return std::string("set terminal ") + (cairo ? "pngcairo" : "png") + " size " +
         std::to_string(width) + "," + std::to_string(height) + "\nset output '" + png_path +
         "'\nset grid\nset datafile separator ','\nset key autotitle columnhead\n";
}

bool RunGnuplot(const std::string& png_path, const std::string& script) {
  if (!GnuplotAvailable()) return false;
  const std::filesystem::path gp = std::filesystem::path(png_path).replace_extension(".gp");
  WriteFileAtomic(gp.string(), script);
  const std::string cmd = "gnuplot '" + gp.string() + "' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    LOG(WARNING) << "gnuplot failed on " << gp.string();
    return false;
  }
  return std::filesystem::exists(png_path);
}

}  // namespace softdob
