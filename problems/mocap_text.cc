#include <charconv>
#include <cmath>
#include <sstream>

#include "problems/internal/mocap_text.h"

namespace softdob::internal {

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  // A UTF-8 byte-order mark (a file re-saved by a spreadsheet on Windows) is not content.
  size_t begin = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    size_t stop = end;
    if (stop > begin && text[stop - 1] == '\r') --stop;
    lines.emplace_back(text, begin, stop - begin);
    begin = end + 1;
  }
  return lines;
}

std::vector<std::string> SplitCells(std::string_view line) {
  std::vector<std::string> cells;
  size_t begin = 0;
  while (true) {
    size_t end = line.find(',', begin);
    if (end == std::string_view::npos) end = line.size();
    std::string_view cell = line.substr(begin, end - begin);
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') {
      cell = cell.substr(1, cell.size() - 2);
    }
    cells.emplace_back(cell);
    if (end == line.size()) break;
    begin = end + 1;
  }
  return cells;
}

bool ParseNumber(std::string_view cell, double* value) {
  if (cell.empty()) return false;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, *value);
  return ec == std::errc() && ptr == last && std::isfinite(*value);
}

bool AllEmpty(const std::vector<std::string>& cells) {
  for (const auto& c : cells) {
    if (!c.empty()) return false;
  }
  return true;
}

Eigen::Quaterniond CheckedQuaternion(double x, double y, double z, double w,
                                     const std::string& path, int line,
                                     const std::string& field) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kMaxQuaternionNormError)) {
    std::ostringstream m;
    m << "quaternion (x, y, z, w) = (" << x << ", " << y << ", " << z << ", " << w
      << ") has norm " << norm << ", not 1 (tolerance " << kMaxQuaternionNormError
      << "): columns swapped, or not a quaternion?";
    throw InputError(path, line, field, m.str());
  }
  return q.normalized();
}

void CheckIncreasingTime(const FrameRecording& r, const std::string& field) {
  for (int k = 1; k < r.samples(); ++k) {
    if (!(r.t[k] > r.t[k - 1])) {
      std::ostringstream m;
      m.precision(10);
      m << "time " << r.t[k] << " s is " << (r.t[k] == r.t[k - 1] ? "equal to" : "before")
        << " the previous row's " << r.t[k - 1] << " s (line " << r.lines[k - 1]
        << "): time must be strictly increasing";
      throw InputError(r.path, r.lines[k], field, m.str());
    }
  }
}

}  // namespace softdob::internal
