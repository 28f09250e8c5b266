// OptiTrack Motive CSV exports, format 1.2x (mocap_import.h; docs/mocap.md). The layout:
//   line 1    Format Version,1.23,Take Name,...,Rotation Type,Quaternion,Length Units,
//             Millimeters,Coordinate Space,Global,...        (key, value pairs)
//   line 2    blank
//   then      ,Type,Rigid Body,...,Rigid Body Marker,...,Marker,...
//             ,Name,base,...
//             ,ID,1,...                   (optional)
//             ,Parent,...                 (optional; newer exports)
//             ,,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,...
//             Frame,Time (Seconds),[TimeCode,]X,Y,Z,W,X,Y,Z,...
//   data      0,0.000000,[00:00:00:00,]0.01,...
// A column belongs to a rigid body when its Type is "Rigid Body"; its group (Rotation,
// Position, Mean Marker Error, ...) and axis (X, Y, Z, W) come from the last two header
// rows. Everything else (markers, marker errors, a TimeCode) is ignored.

#include <glog/logging.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "problems/csv_table.h"
#include "problems/internal/mocap_text.h"
#include "problems/mocap_import.h"

namespace softdob {
namespace {

using internal::SplitCells;

std::string ColumnField(size_t c, const std::string& what = "") {
  return "column " + std::to_string(c + 1) + (what.empty() ? "" : " (" + what + ")");
}

const std::string& Cell(const std::vector<std::string>& cells, size_t c) {
  static const std::string kEmpty;
  return c < cells.size() ? cells[c] : kEmpty;
}

double LengthScale(const std::string& units) {
  if (units == "Meters" || units == "m") return 1.0;
  if (units == "Centimeters" || units == "cm") return 1e-2;
  if (units == "Millimeters" || units == "mm") return 1e-3;
  return 0.0;
}

// The first row's key/value pairs.
MotiveHeader ParseHeaderRow(const std::vector<std::string>& cells, const std::string& path) {
  if (Cell(cells, 0) != "Format Version") {
    throw InputError(path, 1, ColumnField(0),
                     "not an OptiTrack Motive CSV export: its first row starts with '" +
                         Cell(cells, 0) +
                         "', not 'Format Version' (a plain frame log is --format=frames)");
  }
  MotiveHeader h;
  std::map<std::string, size_t> at;  // key -> column of its value
  for (size_t c = 0; c + 1 < cells.size(); c += 2) at[cells[c]] = c + 1;
  h.format_version = cells.size() > 1 ? cells[1] : "";
  if (h.format_version.rfind("1.2", 0) != 0) {
    LOG(WARNING) << path << ":1: Format Version " << h.format_version
                 << ": not 1.2x, the versions this reader knows; reading it as 1.2x";
  }
  if (at.count("Capture Frame Rate")) {
    internal::ParseNumber(cells[at["Capture Frame Rate"]], &h.capture_frame_rate);
  }
  h.rotation_type = at.count("Rotation Type") ? cells[at["Rotation Type"]] : "Quaternion";
  if (h.rotation_type != "Quaternion") {
    throw InputError(path, 1, ColumnField(at["Rotation Type"], "Rotation Type"),
                     "rotations are Euler angles (" + h.rotation_type +
                         "); softdob reads quaternions only: re-export with Rotation Type "
                         "Quaternion (Motive's CSV export options)");
  }
  if (!at.count("Length Units")) {
    throw InputError(path, 1, "Length Units",
                     "missing from the header row: cannot tell m from mm (add 'Length "
                     "Units,Meters' or re-export)");
  }
  h.length_units = cells[at["Length Units"]];
  h.length_scale = LengthScale(h.length_units);
  if (h.length_scale == 0.0) {
    throw InputError(path, 1, ColumnField(at["Length Units"], "Length Units"),
                     "unknown unit '" + h.length_units +
                         "': expected Meters, Centimeters or Millimeters");
  }
  h.coordinate_space = at.count("Coordinate Space") ? cells[at["Coordinate Space"]] : "Global";
  LOG_IF(WARNING, h.coordinate_space != "Global")
      << path << ":1: Coordinate Space " << h.coordinate_space
      << ": rigid bodies are read as given (poses are taken relative to the base body)";
  return h;
}

// 0-based line indices of the header rows below the key/value row.
struct HeaderRows {
  int type = -1, name = -1, id = -1, parent = -1, group = -1, axis = -1;
};

HeaderRows FindHeaderRows(const std::vector<std::string>& lines, const std::string& path) {
  HeaderRows h;
  int last_unlabelled = -1;
  for (int k = 1; k < static_cast<int>(lines.size()); ++k) {
    const std::vector<std::string> cells = SplitCells(lines[k]);
    if (internal::AllEmpty(cells)) continue;
    const std::string label = !Cell(cells, 0).empty() ? cells[0] : Cell(cells, 1);
    if (Cell(cells, 0) == "Frame") {
      h.axis = k;
      break;
    }
    double number;
    if (internal::ParseNumber(Cell(cells, 0), &number)) {  // data before the header
      throw InputError(path, k + 1, ColumnField(0),
                       "a data row before the 'Frame,Time (Seconds),...' header row: not a "
                       "Motive export with its header (export with Header information on)");
    }
    if (label == "Type") h.type = k;
    if (label == "Name") h.name = k;
    if (label == "ID") h.id = k;
    if (label == "Parent") h.parent = k;
    if (Cell(cells, 0).empty() && Cell(cells, 1).empty()) last_unlabelled = k;
  }
  if (h.axis < 0) {
    throw InputError(path, static_cast<int>(lines.size()), "",
                     "no 'Frame,Time (Seconds),...' header row: not a Motive export with its "
                     "header (export with Header information on)");
  }
  h.group = last_unlabelled == h.axis - 1 ? last_unlabelled : -1;
  const char* missing = h.type < 0 ? "Type" : h.name < 0 ? "Name" : h.group < 0 ? "Rotation/Position" : nullptr;
  if (missing) {
    throw InputError(path, h.axis + 1, "", std::string("no '") + missing +
                                               "' header row above the 'Frame' row");
  }
  return h;
}

// The 7 columns of one rigid body: rotation x, y, z, w, then position x, y, z.
struct BodyColumns {
  int c[7] = {-1, -1, -1, -1, -1, -1, -1};
};

BodyColumns FindBody(const std::vector<std::vector<std::string>>& rows, const HeaderRows& h,
                     const std::string& body, const std::string& role, const std::string& path) {
  const auto& type = rows[h.type];
  const auto& name = rows[h.name];
  BodyColumns b;
  std::string id;
  std::vector<std::string> others;
  for (size_t c = 0; c < type.size(); ++c) {
    if (type[c] != "Rigid Body") continue;
    if (Cell(name, c) != body) {
      if (others.empty() || others.back() != Cell(name, c)) others.push_back(Cell(name, c));
      continue;
    }
    const std::string this_id = h.id >= 0 ? Cell(rows[h.id], c) : "";
    if (id.empty()) id = this_id;
    if (this_id != id) {
      throw InputError(path, h.id + 1, ColumnField(c, "ID"),
                       "two rigid bodies named '" + body + "' (IDs " + id + " and " + this_id + ")");
    }
    const std::string& group = Cell(rows[h.group], c);
    const std::string& axis = Cell(rows[h.axis], c);
    const int base = group == "Rotation" ? 0 : group == "Position" ? 4 : -1;
    const size_t a = std::string("XYZW").find(axis);
    if (base < 0 || axis.size() != 1 || a == std::string::npos || (base == 4 && a == 3)) continue;
    b.c[base + a] = static_cast<int>(c);
  }
  std::string list;
  for (const auto& o : others) list += (list.empty() ? "" : ", ") + o;
  if (b.c[4] < 0 && b.c[0] < 0) {
    throw InputError(path, h.name + 1, "Name",
                     "no rigid body '" + body + "' (" + role + " in the rigid-body map); the "
                     "export's rigid bodies: " + (list.empty() ? "none" : list));
  }
  static const char* kNames[7] = {"Rotation X", "Rotation Y", "Rotation Z", "Rotation W",
                                  "Position X", "Position Y", "Position Z"};
  for (int i = 0; i < 7; ++i) {
    if (b.c[i] < 0) {
      throw InputError(path, h.axis + 1, "rigid body '" + body + "'",
                       std::string("no ") + kNames[i] + " column" +
                           (i == 3 ? " (an Euler export? softdob reads quaternions only)" : ""));
    }
  }
  return b;
}

// One rigid body's pose in a data row; false when its cells are blank (a dropped frame).
bool ReadPose(const std::vector<std::string>& cells, const BodyColumns& b,
              const std::string& body, double scale, const std::string& path, int line,
              RigidPose* pose) {
  double v[7];
  int blank = 0;
  for (int i = 0; i < 7; ++i) {
    const std::string& s = cells[b.c[i]];
    if (s.empty()) {
      ++blank;
      continue;
    }
    if (!internal::ParseNumber(s, &v[i])) {
      static const char* kAxes[7] = {"Rotation X", "Rotation Y", "Rotation Z", "Rotation W",
                                     "Position X", "Position Y", "Position Z"};
      throw InputError(path, line, ColumnField(b.c[i], body + " " + kAxes[i]),
                       "not a number: '" + s + "'");
    }
  }
  if (blank > 0) return false;
  pose->rotation = internal::CheckedQuaternion(v[0], v[1], v[2], v[3], path, line,
                                               ColumnField(b.c[0], body + " Rotation X..W"));
  pose->position = scale * Eigen::Vector3d(v[4], v[5], v[6]);
  return true;
}

}  // namespace

FrameRecording ParseMotiveCsv(const std::string& text, const std::string& path,
                              const RigidBodyMap& map) {
  const std::vector<std::string> lines = internal::SplitLines(text);
  if (lines.empty()) throw InputError(path, 0, "", "empty file: not a Motive export");
  FrameRecording r;
  r.path = path;
  r.format = "motive";
  r.header = ParseHeaderRow(SplitCells(lines[0]), path);
  const HeaderRows h = FindHeaderRows(lines, path);
  std::vector<std::vector<std::string>> rows(h.axis + 1);
  for (int k : {h.type, h.name, h.id, h.parent, h.group, h.axis}) {
    if (k >= 0) rows[k] = SplitCells(lines[k]);
  }
  const size_t columns = rows[h.axis].size();
  // The time column (Frame, Time (Seconds) and, in some exports, a TimeCode lead the row;
  // data columns are named X, Y, Z, W, ...).
  size_t time_col = 0;
  for (size_t c = 1; c < columns && time_col == 0; ++c) {
    if (rows[h.axis][c] == "Time (Seconds)") time_col = c;
  }
  if (time_col == 0) {
    throw InputError(path, h.axis + 1, ColumnField(1),
                     "no 'Time (Seconds)' column after 'Frame' (got '" + Cell(rows[h.axis], 1) + "')");
  }
  r.body_names.push_back(map.base);
  for (const auto& s : map.segments) r.body_names.push_back(s);
  std::vector<BodyColumns> bodies;
  for (int b = 0; b < r.bodies(); ++b) {
    const std::string role = b == 0 ? "base" : "segments[" + std::to_string(b - 1) + "]";
    bodies.push_back(FindBody(rows, h, r.body_names[b], role, path));
  }
  const double scale = r.header.length_scale;
  for (int k = h.axis + 1; k < static_cast<int>(lines.size()); ++k) {
    std::vector<std::string> cells = SplitCells(lines[k]);
    if (internal::AllEmpty(cells)) continue;
    const int line = k + 1;
    size_t used = cells.size();
    while (used > columns && cells[used - 1].empty()) --used;  // trailing commas
    if (used != columns) {
      throw InputError(path, line, ColumnField(std::min(used, columns)),
                       "expected " + std::to_string(columns) + " cells (the header's columns, line " +
                           std::to_string(h.axis + 1) + "), got " + std::to_string(used));
    }
    double t;
    if (!internal::ParseNumber(cells[time_col], &t)) {
      throw InputError(path, line, ColumnField(time_col, "Time (Seconds)"),
                       "not a number: '" + cells[time_col] + "'");
    }
    r.t.push_back(t);
    r.lines.push_back(line);
    r.poses.emplace_back(r.bodies());
    r.missing.emplace_back(r.bodies(), 0);
    r.interpolated.push_back(0);
    for (int b = 0; b < r.bodies(); ++b) {
      r.missing.back()[b] = !ReadPose(cells, bodies[b], r.body_names[b], scale, path, line,
                                      &r.poses.back()[b]);
    }
  }
  if (r.samples() == 0) throw InputError(path, h.axis + 1, "", "no data rows after the header");
  internal::CheckIncreasingTime(r, ColumnField(time_col, "Time (Seconds)"));
  return r;
}

FrameRecording ReadMotiveCsv(const std::string& path, const RigidBodyMap& map) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::stringstream s;
  s << in.rdbuf();
  return ParseMotiveCsv(s.str(), path, map);
}

}  // namespace softdob

namespace softdob {
namespace {

// The header rows of FormatMotiveCsv: `meta` untyped columns, then 8 per body (7 with
// markers off), then an unlabelled marker's X, Y, Z.
void WriteMotiveHeader(const FrameRecording& r, const MotiveExportOptions& o, std::ostream& s) {
  s << "Format Version," << o.format_version << ",Take Name,softdob,Capture Frame Rate,"
    << o.frame_rate << ",Export Frame Rate," << o.frame_rate
    << ",Capture Start Time,2026-01-01 12.00.00.000 PM,Total Frames in Take," << r.samples()
    << ",Total Exported Frames," << r.samples()
    << ",Rotation Type,Quaternion,Length Units," << o.length_units
    << ",Coordinate Space,Global\n\n";
  const std::string meta = o.timecode ? ",," : ",";
  auto row = [&](const std::string& label, auto cell, const std::string& marker) {
    s << label << (o.timecode ? "," : "");
    for (int b = 0; b < r.bodies(); ++b) {
      for (int c = 0; c < (o.markers ? 8 : 7); ++c) s << "," << cell(b, c);
    }
    if (o.markers) s << "," << marker << "," << marker << "," << marker;
    s << "\n";
  };
  row(",Type", [](int, int) { return std::string("Rigid Body"); }, "Marker");
  row(",Name", [&](int b, int) { return r.body_names[b]; }, "Unlabeled 1000");
  row(",ID", [](int b, int) { return std::to_string(b + 1); }, "1000");
  if (o.parent_row) row(",Parent", [](int, int) { return std::string(); }, "");
  row(",", [](int, int c) { return std::string(c < 4 ? "Rotation" : c < 7 ? "Position" : "Mean Marker Error"); },
      "Position");
  s << "Frame,Time (Seconds)" << (o.timecode ? ",TimeCode" : "");
  for (int b = 0; b < r.bodies(); ++b) s << (o.markers ? ",X,Y,Z,W,X,Y,Z," : ",X,Y,Z,W,X,Y,Z");
  if (o.markers) s << ",X,Y,Z";
  s << "\n";
}

}  // namespace

std::string FormatMotiveCsv(const FrameRecording& r, const MotiveExportOptions& o) {
  const double scale = LengthScale(o.length_units);
  CHECK_GT(scale, 0.0) << "unknown length unit " << o.length_units;
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(o.decimals);
  WriteMotiveHeader(r, o, s);
  for (int k = 0; k < r.samples(); ++k) {
    s << k << "," << r.t[k];
    if (o.timecode) {
      const int frames = static_cast<int>(std::lround(r.t[k] * 30.0));  // 30 fps timecode
      char tc[32];
      std::snprintf(tc, sizeof tc, "%02d:%02d:%02d:%02d", frames / 108000, frames / 1800 % 60,
                    frames / 30 % 60, frames % 30);
      s << "," << tc;
    }
    for (int b = 0; b < r.bodies(); ++b) {
      const bool missing = !r.missing.empty() && r.missing[k][b];
      const RigidPose& X = r.poses[k][b];
      const Eigen::Vector4d q = X.rotation.coeffs();  // x, y, z, w
      const Eigen::Vector3d p = X.position / scale;
      for (int i = 0; i < 7; ++i) {
        s << ",";
        if (!missing) s << (i < 4 ? q[i] : p[i - 4]);
      }
      if (o.markers) s << "," << (missing ? "" : "0.000150");
    }
    if (o.markers) s << ",0.500000,0.250000,0.125000";
    s << "\n";
  }
  return s.str();
}

void WriteMotiveCsv(const std::string& path, const FrameRecording& r,
                    const MotiveExportOptions& options) {
  WriteFileAtomic(path, FormatMotiveCsv(r, options));
}

}  // namespace softdob
