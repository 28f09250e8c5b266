#include "estimation/internal/estimate_html.h"

#include <iomanip>
#include <sstream>

namespace softdob {
namespace {

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:1.5em;max-width:1200px}"
    "table{border-collapse:collapse;font-size:0.85em;margin-bottom:1em}"
    "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}"
    "th{background:#eee}td.l,th.l{text-align:left}tr.given td{font-weight:bold}"
    "img{max-width:100%;border:1px solid #ddd}pre{background:#f6f6f6;padding:0.5em;"
    "overflow:auto;font-size:0.8em}";

std::string Number(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::string Table(const ReportTable& t, const std::string& id) {
  std::ostringstream s;
  s << "<table id=\"" << id << "\"><tr>";
  for (const std::string& c : t.columns) s << "<th>" << HtmlEscape(c) << "</th>";
  s << "</tr>\n";
  for (Eigen::Index r = 0; r < t.data.rows(); ++r) {
    s << "<tr>";
    for (Eigen::Index c = 0; c < t.data.cols(); ++c) s << "<td>" << Number(t.data(r, c)) << "</td>";
    s << "</tr>\n";
  }
  s << "</table>\n";
  return s.str();
}

// A line of the headline: a label and a JSON value (absent: nothing).
void Headline(std::ostringstream& s, const std::string& label, const nlohmann::json& v,
              const std::string& unit = "") {
  if (v.is_null()) return;
  s << "<li>" << HtmlEscape(label) << ": <b>"
    << HtmlEscape(v.is_number()   ? Number(v.get<double>())
                  : v.is_string() ? v.get<std::string>()
                                  : v.dump())
    << "</b>" << unit << "</li>\n";
}

std::string Summary(const nlohmann::json& j) {
  std::ostringstream s;
  s << "<ul id=\"headline\">\n";
  Headline(s, "observer", j.value("observer_description", nlohmann::json()));
  Headline(s, "rows", j.value("rows", nlohmann::json()));
  Headline(s, "rejected samples", j.value("rejected_samples", nlohmann::json()));
  if (j.contains("detection")) {
    const nlohmann::json& d = j["detection"];
    Headline(s, "events", nlohmann::json(d["events"].size()));
    Headline(s, "fraction of samples above ON", d.value("fraction_above_on", nlohmann::json()));
    if (d.contains("calibration")) {
      Headline(s, "calibration hold windows", d["calibration"].value("hold_windows", nlohmann::json()));
      Headline(s, "calibration u tolerance", d["calibration"].value("u_tolerance", nlohmann::json()));
    }
    if (d.contains("localisation")) Headline(s, "localiser covariance", d["localisation"]["covariance"]);
  }
  if (j.contains("contacts")) {
    const nlohmann::json& c = j["contacts"];
    Headline(s, "true contacts detected", nlohmann::json(std::to_string(c["detected"].get<int>()) + " of " +
                                                         std::to_string(c["contacts"].get<int>())));
    Headline(s, "false events", c["false_events"]);
    Headline(s, "median delay", c["median_delay_s"], " s");
    Headline(s, "segment accuracy", c["segment_accuracy"]);
  }
  Headline(s, "RMSE of tau_hat", j.value("rmse_N", nlohmann::json()), " N");
  s << "</ul>\n";
  return s.str();
}

std::string Flags(const std::vector<ReportFlag>& flags) {
  std::ostringstream s;
  s << "<table id=\"flags\"><tr><th class=\"l\">flag</th><th class=\"l\">value</th>"
       "<th class=\"l\">given</th></tr>\n";
  for (const ReportFlag& f : flags) {
    s << "<tr" << (f.given ? " class=\"given\"" : "") << "><td class=\"l\">--" << HtmlEscape(f.name)
      << "</td><td class=\"l\">" << HtmlEscape(f.value) << "</td><td class=\"l\">"
      << (f.given ? "given" : "default") << "</td></tr>\n";
  }
  s << "</table>\n";
  return s.str();
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ReportHtml(const ReportInput& in) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>softdob_estimate: "
    << HtmlEscape(in.title) << "</title><style>" << kStyle << "</style></head>\n"
    << "<body id=\"softdob-report\" data-images-loaded=\"0\" data-images=\"" << in.images.size()
    << "\">\n<h1>softdob_estimate: " << HtmlEscape(in.title) << "</h1>\n<h2>Summary</h2>\n"
    << Summary(in.summary) << "<p id=\"files\">Files:";
  for (const std::string& f : in.files) {
    s << " <a href=\"" << HtmlEscape(f) << "\">" << HtmlEscape(f) << "</a>";
  }
  s << "</p>\n<h2>Plots</h2>\n";
  for (const std::string& img : in.images) {
    s << "<p><a href=\"" << HtmlEscape(img) << "\"><img src=\"" << HtmlEscape(img) << "\" alt=\""
      << HtmlEscape(img) << "\"></a></p>\n";
  }
  if (!in.events.columns.empty()) s << "<h2>Events (events.csv)</h2>\n" << Table(in.events, "events");
  if (!in.contacts.columns.empty()) {
    s << "<h2>True contacts (contacts.csv; status 0 detected, 1 masked, 2 missed)</h2>\n"
      << Table(in.contacts, "contacts");
  }
  s << "<h2>Flags</h2>\n" << Flags(in.flags) << "<h2>summary.json</h2>\n<pre id=\"summary\">"
    << HtmlEscape(in.summary.dump(2)) << "</pre>\n"
    << "<script>window.addEventListener('load',function(){var n=0;"
       "document.querySelectorAll('img').forEach(function(i){if(i.complete&&i.naturalWidth>0)n++;});"
       "document.body.setAttribute('data-images-loaded',n);});</script>\n</body></html>\n";
  return s.str();
}

}  // namespace softdob
