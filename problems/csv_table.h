#ifndef SOFTDOB_PROBLEMS_CSV_TABLE_H_
#define SOFTDOB_PROBLEMS_CSV_TABLE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "problems/errors.h"

namespace softdob {

// A numeric CSV table: one header line naming every column, then one row per line.
// Lines starting with '#' and blank lines are skipped. Every cell must be a finite
// number (no NaN/inf: a lab log with NaN is rejected, not silently propagated).
struct CsvTable {
  std::string path;                  // where it was read from (for error messages)
  std::vector<std::string> columns;  // header names, unique
  std::vector<int> lines;            // 1-based file line of each data row
  Eigen::MatrixXd data;              // rows() data rows x columns.size()

  int rows() const { return static_cast<int>(data.rows()); }
  // Index of a column, or -1 when absent.
  int ColumnIndex(const std::string& name) const;
  // The named column; throws InputError naming the file when absent.
  Eigen::VectorXd Column(const std::string& name) const;
  // Columns named PREFIX0, PREFIX1, ... (consecutive from 0) as a rows x k matrix;
  // k = 0 when PREFIX0 is absent.
  Eigen::MatrixXd Columns(const std::string& prefix) const;
  int CountColumns(const std::string& prefix) const;
};

// Reads a CSV file. Throws InputError (file, line, column) on: missing or empty file,
// header only (when min_rows > 0), duplicate or empty column names, a row with a wrong
// number of cells, a non-numeric, NaN or infinite cell.
CsvTable ReadCsv(const std::string& path, int min_rows = 1);
// The same on text in memory; `name` stands for the file name in error messages.
CsvTable ParseCsv(const std::string& text, const std::string& name, int min_rows = 1);

// Checks that column `name` is strictly increasing and, with max_gap > 0, that no step
// exceeds max_gap (a hole in a log: dropped frames, a paused recorder); throws InputError
// with the line of the first duplicate, decreasing value or gap. `gap_flag` names the
// setting a user would change (e.g. "--max_gap") in the message.
void CheckStrictlyIncreasing(const CsvTable& table, const std::string& name,
                             double max_gap = 0.0, const std::string& gap_flag = "");

// Writes a CSV table (full double precision) through a temporary file in the same folder
// and a rename, so a failed write leaves no half-written file. Throws InputError when the
// folder is not writable. CHECKs that columns.size() == data.cols().
void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const Eigen::MatrixXd& data);

// Writes text through a temporary file and a rename (same guarantees as WriteCsv).
void WriteFileAtomic(const std::string& path, const std::string& contents);

// Creates folder `dir` (and parents) and checks that a file can be created in it;
// throws InputError before any work starts when it cannot.
void EnsureWritableDir(const std::string& dir);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_CSV_TABLE_H_
