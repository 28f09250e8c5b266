#ifndef SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_HTML_H_
#define SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_HTML_H_

// softdob_estimate's OUT/report.html (issue 22): one self-contained page that opens from
// the output folder in any browser (no script library, no style sheet, no network): the
// headline numbers, the plots (estimate.png, events.png by relative link), the events
// table, the per-contact table (with ground truth), the run's flags (those given marked)
// and the whole summary.json; links to every file of the folder. An inline script counts
// the images that loaded into body[data-images-loaded] (scripts/check_report.sh reads it
// from headless Chromium's DOM).

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace softdob {

struct ReportFlag {
  std::string name, value;
  bool given = false;  // not the default
};

struct ReportTable {
  std::vector<std::string> columns;
  Eigen::MatrixXd data;
};

struct ReportInput {
  std::string title;                 // e.g. the log's file name
  nlohmann::json summary;            // summary.json
  ReportTable events, contacts;      // empty columns: none
  std::vector<ReportFlag> flags;
  std::vector<std::string> images;   // file names in the folder (estimate.png, ...)
  std::vector<std::string> files;    // every output file, for the links
};

// Escapes &, <, >, " and '.
std::string HtmlEscape(const std::string& text);
std::string ReportHtml(const ReportInput& in);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_HTML_H_
