#include "problems/csv_table.h"

#include <glog/logging.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

namespace softdob {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

bool IsSkippable(const std::string& line) {
  const std::string t = Trim(line);
  return t.empty() || t[0] == '#';
}

CsvTable ParseCsvStream(std::istream& in, const std::string& path, int min_rows) {
  CsvTable table;
  table.path = path;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  std::vector<double> values;
  while (std::getline(in, line)) {
    ++line_no;
    if (IsSkippable(line)) continue;
    std::vector<std::string> cells = SplitCells(line);
    if (!have_header) {
      std::set<std::string> seen;
      for (size_t c = 0; c < cells.size(); ++c) {
        if (cells[c].empty()) {
          throw InputError(path, line_no, "column " + std::to_string(c + 1),
                           "empty column name in header");
        }
        if (!seen.insert(cells[c]).second) {
          throw InputError(path, line_no, cells[c], "duplicate column name in header");
        }
      }
      table.columns = cells;
      have_header = true;
      continue;
    }
    if (cells.size() != table.columns.size()) {
      throw InputError(path, line_no, "", "expected " + std::to_string(table.columns.size()) +
                                              " cells, got " + std::to_string(cells.size()));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string& s = cells[c];
      double v = 0.0;
      const char* first = s.data();
      const char* last = s.data() + s.size();
      if (!s.empty() && *first == '+') ++first;
      const auto [ptr, ec] = std::from_chars(first, last, v);
      if (s.empty() || ec != std::errc() || ptr != last) {
        throw InputError(path, line_no, table.columns[c], "not a number: '" + s + "'");
      }
      if (!std::isfinite(v)) {
        throw InputError(path, line_no, table.columns[c], "non-finite value '" + s + "'");
      }
      values.push_back(v);
    }
    table.lines.push_back(line_no);
  }
  if (!have_header) throw InputError(path, 0, "", "empty file: expected a header line");
  if (static_cast<int>(table.lines.size()) < min_rows) {
    throw InputError(path, line_no, "", "expected at least " + std::to_string(min_rows) +
                                            " data rows, got " +
                                            std::to_string(table.lines.size()));
  }
  const Eigen::Index cols = static_cast<Eigen::Index>(table.columns.size());
  const Eigen::Index rows = static_cast<Eigen::Index>(table.lines.size());
  table.data = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                              Eigen::RowMajor>>(values.data(), rows, cols);
  return table;
}

}  // namespace

int CsvTable::ColumnIndex(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::VectorXd CsvTable::Column(const std::string& name) const {
  const int c = ColumnIndex(name);
  if (c < 0) throw InputError(path, 1, name, "required column is missing from the header");
  return data.col(c);
}

int CsvTable::CountColumns(const std::string& prefix) const {
  int k = 0;
  while (ColumnIndex(prefix + std::to_string(k)) >= 0) ++k;
  return k;
}

Eigen::MatrixXd CsvTable::Columns(const std::string& prefix) const {
  const int k = CountColumns(prefix);
  Eigen::MatrixXd out(data.rows(), k);
  for (int i = 0; i < k; ++i) out.col(i) = data.col(ColumnIndex(prefix + std::to_string(i)));
  return out;
}

CsvTable ReadCsv(const std::string& path, int min_rows) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", std::string("cannot open file: ") + std::strerror(errno));
  return ParseCsvStream(in, path, min_rows);
}

CsvTable ParseCsv(const std::string& text, const std::string& name, int min_rows) {
  std::istringstream in(text);
  return ParseCsvStream(in, name, min_rows);
}

void CheckStrictlyIncreasing(const CsvTable& table, const std::string& name, double max_gap,
                             const std::string& gap_flag) {
  const Eigen::VectorXd t = table.Column(name);
  for (Eigen::Index i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) {
      throw InputError(table.path, table.lines[i], name,
                       t[i] == t[i - 1] ? "duplicate timestamp " + std::to_string(t[i])
                                        : "timestamp " + std::to_string(t[i]) +
                                              " is before the previous one " +
                                              std::to_string(t[i - 1]));
    }
    if (max_gap > 0.0 && t[i] - t[i - 1] > max_gap) {
      std::ostringstream m;
      m << "gap of " << t[i] - t[i - 1] << " s after " << t[i - 1] << " s is longer than the "
        << "limit of " << max_gap << " s (dropped samples?"
        << (gap_flag.empty() ? "" : " raise " + gap_flag + " if the log is sampled that slowly")
        << ")";
      throw InputError(table.path, table.lines[i], name, m.str());
    }
  }
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, 0, "", "cannot write (folder missing or not writable)");
    out << contents;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(path, 0, "", "write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path, 0, "", "cannot rename temporary file into place: " + ec.message());
  }
}

void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const Eigen::MatrixXd& data) {
  CHECK_EQ(static_cast<Eigen::Index>(columns.size()), data.cols())
      << "WriteCsv: expected " << data.cols() << " column names, got " << columns.size();
  std::ostringstream out;
  out << std::setprecision(17);
  for (size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << "\n";
  for (Eigen::Index r = 0; r < data.rows(); ++r) {
    for (Eigen::Index c = 0; c < data.cols(); ++c) out << (c ? "," : "") << data(r, c);
    out << "\n";
  }
  WriteFileAtomic(path, out.str());
}

void EnsureWritableDir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, 0, "--out", "cannot create folder: " + ec.message());
  const fs::path probe = fs::path(dir) / (".softdob_write_test" + std::to_string(::getpid()));
  std::ofstream out(probe);
  if (!out) throw InputError(dir, 0, "--out", "folder is not writable");
  out.close();
  fs::remove(probe, ec);
}

}  // namespace softdob
