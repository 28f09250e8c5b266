#ifndef SOFTDOB_PROBLEMS_INTERNAL_MOCAP_TEXT_H_
#define SOFTDOB_PROBLEMS_INTERNAL_MOCAP_TEXT_H_

// Text helpers of the motion-capture readers (mocap_import.h): lines with their numbers,
// comma-separated cells, numbers, and the checks on poses shared by both formats.

#include <string>
#include <string_view>
#include <vector>

#include "problems/mocap_import.h"

namespace softdob::internal {

// The file's lines without their line ends ("\n" or "\r\n") and without a leading UTF-8
// byte-order mark; line k + 1 is lines[k].
std::vector<std::string> SplitLines(const std::string& text);

// The cells of a CSV line, trimmed of spaces; surrounding double quotes are removed (Motive
// quotes no cell, but a spreadsheet that re-saved the file may). "a,,b" has 3 cells.
std::vector<std::string> SplitCells(std::string_view line);

// Parses a whole cell as a finite double; false when empty, not a number or not finite.
bool ParseNumber(std::string_view cell, double* value);

// Whether every cell is empty (a blank row: "" or ",,,").
bool AllEmpty(const std::vector<std::string>& cells);

// Normalises (x, y, z, w) read from `path`:`line`, `field`; throws InputError when
// | |q| - 1 | > kMaxQuaternionNormError.
Eigen::Quaterniond CheckedQuaternion(double x, double y, double z, double w,
                                     const std::string& path, int line,
                                     const std::string& field);

// Throws InputError at the first sample whose time is not after the previous one.
void CheckIncreasingTime(const FrameRecording& r, const std::string& field);

}  // namespace softdob::internal

#endif  // SOFTDOB_PROBLEMS_INTERNAL_MOCAP_TEXT_H_
