// softdob_frames: motion capture in. Turns an OptiTrack Motive CSV export or a plain frame
// log into the pipeline's motion log (t, q0.., u0..), with the PCC fit's residual and the
// twist about the backbone that PCC cannot represent (problems/mocap_import.h,
// docs/mocap.md).
//
//   softdob_frames --model=M.yaml --input=take.csv --format=motive --rigid_bodies=MAP.yaml
//       [--inputs=U.csv --time_offset=0] [--max_interp=0.05] [--calibrate=REST.csv]
//       --out=DIR
//
// Writes DIR/log.csv (t [s], q0.. [m], u0.. with --inputs), DIR/fit.csv (t, per segment k:
// position_error{k} [m], rotation_error{k} [rad], twist{k} [rad], residual{k}),
// DIR/summary.json and, with gnuplot, DIR/frames.png. Exit 0 on success, 2 on bad input.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/internal/gnuplot.h"
#include "problems/internal/mocap_text.h"
#include "problems/internal/tool_main.h"
#include "problems/mocap_import.h"
#include "problems/model_io.h"

DEFINE_string(model, "", "Model file (YAML, SI units; see problems/model_io.h). Required.");
DEFINE_string(input, "", "The motion capture: a Motive CSV export or a frames CSV. Required.");
DEFINE_string(format, "", "motive (OptiTrack Motive CSV export, format 1.2x, quaternions) or "
                          "frames (t, e{k}_x,y,z [m], e{k}_qx..qw or e{k}_R11..R33). Required.");
DEFINE_string(rigid_bodies, "",
              "--format=motive: YAML map of Motive rigid-body names, 'base: NAME' and "
              "'segments: [NAME, ...]' (base to tip, one per model segment). Required there.");
DEFINE_string(inputs, "",
              "Controller log CSV (t [s], u0..u{nu-1}: N m or Pa), resampled onto the mocap "
              "times by zero-order hold; rows outside its time span are dropped.");
DEFINE_double(time_offset, 0.0,
              "Controller clock minus mocap clock [s]: mocap time t takes the command in force "
              "at t + time_offset.");
DEFINE_double(max_interp, 0.0,
              "Dropped frames: a body's gap between two measured frames of at most this many "
              "seconds is filled (positions linearly, orientations by slerp); longer gaps drop "
              "their rows. 0: drop every incomplete row. [s], >= 0.");
DEFINE_string(calibrate, "",
              "A recording (same format and rigid bodies as --input) at the known posture "
              "--calibration_q: gives each segment body's fixed offset to its PCC frame.");
DEFINE_string(calibration_q, "",
              "The posture of the --calibrate recording, nq comma-separated values [m] "
              "(default: straight, all zero).");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_bool(plots, true, "Write DIR/frames.png when gnuplot is installed.");

namespace softdob {
namespace {

Eigen::VectorXd ParseQ(const std::string& text, int nq) {
  if (text.empty()) return Eigen::VectorXd::Zero(nq);
  std::vector<double> v;
  for (const std::string& item : SplitCommaList(text)) {
    double x;
    if (!internal::ParseNumber(item, &x)) {
      throw InputError("", 0, "--calibration_q", "not a finite number: '" + item + "'");
    }
    v.push_back(x);
  }
  if (static_cast<int>(v.size()) != nq) {
    throw InputError("", 0, "--calibration_q", "expected " + std::to_string(nq) + " values, got " +
                                                   std::to_string(v.size()));
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), nq);
}

nlohmann::json MedianMax(Eigen::VectorXd v, bool absolute) {
  if (absolute) v = v.cwiseAbs();
  std::vector<double> s(v.data(), v.data() + v.size());
  if (s.empty()) return {{"median", nullptr}, {"max", nullptr}};
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  return {{"median", s[s.size() / 2]}, {"max", v.maxCoeff()}};
}

nlohmann::json CalibrationJson(const FrameCalibration& cal, const FrameRecording& rest) {
  if (cal.offsets.empty()) return nullptr;
  nlohmann::json j = {{"file", FLAGS_calibrate},
                      {"samples", cal.samples},
                      {"q_rest_m", std::vector<double>(cal.q_rest.data(), cal.q_rest.data() + cal.q_rest.size())}};
  nlohmann::json bodies = nlohmann::json::array();
  for (size_t b = 1; b < cal.offsets.size(); ++b) {
    const Eigen::Vector4d q = cal.offsets[b].rotation.coeffs();
    const Eigen::Vector3d& p = cal.offsets[b].position;
    bodies.push_back({{"body", rest.body_names[b]},
                      {"position_m", {p.x(), p.y(), p.z()}},
                      {"quaternion_xyzw", {q[0], q[1], q[2], q[3]}},
                      {"angle_rad", cal.offsets[b].rotation.angularDistance(Eigen::Quaterniond::Identity())},
                      {"rest_position_spread_m", cal.position_spread[b]},
                      {"rest_rotation_spread_rad", cal.rotation_spread[b]}});
  }
  j["offsets"] = bodies;  // X_BkSk: segment k's PCC frame in its rigid body's frame
  return j;
}

nlohmann::json SummaryJson(const Model& model, const FrameRecording& rec, const GapFillStats& gaps,
                           const MocapImport& f, const nlohmann::json& calibration) {
  const int n = model.num_segments(), rows = static_cast<int>(f.rows.size());
  nlohmann::json j = {{"input", FLAGS_input}, {"format", FLAGS_format}, {"model", FLAGS_model},
                      {"frames_read", gaps.read}, {"frames_dropped", gaps.dropped},
                      {"frames_interpolated", gaps.interpolated},
                      {"frames_outside_inputs", f.outside_inputs}, {"rows_written", rows},
                      {"max_interp_s", FLAGS_max_interp}, {"longest_gap_s", gaps.longest_gap},
                      {"time_span_s", {f.log(0, 0), f.log(rows - 1, 0)}},
                      {"inputs", FLAGS_inputs.empty() ? nlohmann::json() : nlohmann::json(FLAGS_inputs)},
                      {"time_offset_s", FLAGS_time_offset},
                      {"calibration", calibration}};
  if (rec.format == "motive") {
    j["motive"] = {{"format_version", rec.header.format_version},
                   {"capture_frame_rate_hz", rec.header.capture_frame_rate},
                   {"length_units", rec.header.length_units},
                   {"coordinate_space", rec.header.coordinate_space},
                   {"rigid_bodies", rec.body_names}};
  }
  nlohmann::json segs = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    segs.push_back({{"segment", i + 1},
                    {"position_error_m", MedianMax(f.fit.col(1 + i), false)},
                    {"rotation_error_rad", MedianMax(f.fit.col(1 + n + i), false)},
                    {"twist_abs_rad", MedianMax(f.fit.col(1 + 2 * n + i), true)},
                    {"residual", MedianMax(f.fit.col(1 + 3 * n + i), false)}});
  }
  j["segments"] = segs;
  return j;
}

bool Plot(const std::filesystem::path& out, int n, int nq, int rows) {
  const std::string log = (out / "log.csv").string(), fit = (out / "fit.csv").string();
  // About 1000 points per curve, one per plot-area pixel or so (gnuplot's cairo terminal
  // takes seconds on every frame of a long take at 100 Hz; the CSVs have them all).
  const int k = std::max(1, rows / 1000);
  const std::string every = " every " + std::to_string(k);
  std::ostringstream s;
  s << GnuplotHeader((out / "frames.png").string(), 1000, 900) << "set termoption noenhanced\n"
    << "set multiplot layout 3,1 title 'softdob_frames: q, PCC fit residual and twist from "
    << std::filesystem::path(FLAGS_input).filename().string() << "'\n"
    << "set xlabel 't [s]'\nset key outside right\nset lmargin 12\nset rmargin 24\n"
    << "set title 'PCC coordinates q from the frames"
    << (k > 1 ? " (1 frame in " + std::to_string(k) + " shown)" : std::string()) << "'\n"
    << "set ylabel 'q [m]'\nplot ";
  for (int a = 0; a < nq; ++a) {
    s << (a ? ", " : "") << "'" << log << "'" << every << " using 1:" << 2 + a << " with lines lw 2 title 'q" << a << "'";
  }
  s << "\nset title 'PCC fit residual: position of each segment end [mm]'\nset ylabel 'error [mm]'\nplot ";
  for (int i = 0; i < n; ++i) {
    s << (i ? ", " : "") << "'" << fit << "'" << every << " using 1:($" << 2 + i << "*1000) with lines lw 2 title 'segment " << i + 1 << "'";
  }
  s << "\nset title 'twist about the backbone (not representable by PCC) [deg]'\nset ylabel 'twist [deg]'\nplot ";
  for (int i = 0; i < n; ++i) {
    s << (i ? ", " : "") << "'" << fit << "'" << every << " using 1:($" << 2 + 2 * n + i << "*180/pi) with lines lw 2 title 'segment " << i + 1 << "'";
  }
  s << "\nunset multiplot\n";
  return RunGnuplot((out / "frames.png").string(), s.str());
}

// A twist PCC cannot represent is a sign of mislabelled rigid bodies or of a rigid body's
// frame not aligned with its segment's (run --calibrate): say so.
void WarnTwist(const MocapImport& f, int n) {
  for (int i = 0; i < n; ++i) {
    const double median = MedianMax(f.fit.col(1 + 2 * n + i), true)["median"].get<double>();
    LOG_IF(WARNING, median > 5.0 * M_PI / 180.0)
        << FLAGS_input << ": segment " << i + 1 << " twists about its backbone by "
        << median * 180.0 / M_PI << " deg (median), which PCC cannot represent: are the rigid "
        << "bodies' frames aligned with the segments (--calibrate) and the map's order right?";
  }
}

void CheckFlags() {
  for (const auto& [flag, value] : {std::pair{"--model", FLAGS_model}, {"--input", FLAGS_input},
                                    {"--format", FLAGS_format}, {"--out", FLAGS_out}}) {
    if (value.empty()) throw InputError("", 0, flag, std::string("required (") + flag + "=...)");
  }
  // The other settings are checked by ImportMocap.
  LOG_IF(WARNING, FLAGS_format == "frames" && !FLAGS_rigid_bodies.empty())
      << "--rigid_bodies is ignored with --format=frames (its frames are e1..en)";
}

int Run() {
  const auto start = std::chrono::steady_clock::now();
  CheckFlags();
  EnsureWritableDir(FLAGS_out);
  const std::filesystem::path out(FLAGS_out);
  const Model model = ReadModelFile(FLAGS_model);
  if (const std::string e = ValidateModel(model); !e.empty()) throw InputError(FLAGS_model, 0, "", e);
  MocapImportSettings settings;
  settings.input = FLAGS_input;
  settings.format = FLAGS_format;
  settings.rigid_bodies = FLAGS_rigid_bodies;
  settings.inputs = FLAGS_inputs;
  settings.time_offset = FLAGS_time_offset;
  settings.max_interp = FLAGS_max_interp;
  settings.calibrate = FLAGS_calibrate;
  settings.calibration_q = ParseQ(FLAGS_calibration_q, model.nq());
  const MocapImport f = ImportMocap(model, settings);
  const FrameRecording& rec = f.recording;
  const GapFillStats& gaps = f.gaps;
  nlohmann::json cal_json;
  if (!FLAGS_calibrate.empty()) cal_json = CalibrationJson(f.calibration, f.rest);
  const std::vector<std::string> cols = f.LogColumns(model), fit_cols = f.FitColumns(model);
  WarnTwist(f, model.num_segments());
  WriteCsv((out / "log.csv").string(), cols, f.log);
  WriteCsv((out / "fit.csv").string(), fit_cols, f.fit);
  nlohmann::json j = SummaryJson(model, rec, gaps, f, cal_json);
  j["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");
  const bool plotted = FLAGS_plots && Plot(out, model.num_segments(), model.nq(), static_cast<int>(f.rows.size()));
  std::cout << "softdob_frames: " << gaps.read << " frames read, " << gaps.interpolated
            << " interpolated, " << gaps.dropped << " dropped"
            << (FLAGS_inputs.empty() ? "" : ", " + std::to_string(f.outside_inputs) + " outside --inputs")
            << "; wrote " << f.rows.size() << " rows to " << (out / "log.csv").string()
            << ", fit.csv, summary.json" << (plotted ? ", frames.png" : " (no plot)") << "\n";
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_frames",
      "Motion capture in: PCC coordinates q from OptiTrack Motive exports or frame logs.\n"
      "  softdob_frames --model=M.yaml --input=FILE --format=motive|frames\n"
      "      [--rigid_bodies=MAP.yaml] [--inputs=U.csv] [--time_offset=S] [--max_interp=S]\n"
      "      [--calibrate=REST.csv [--calibration_q=...]] --out=DIR\n"
      "Writes DIR/log.csv (t [s], q0.. [m], u0.. with --inputs, by zero-order hold),\n"
      "DIR/fit.csv (per segment: position_error [m], rotation_error [rad], twist [rad],\n"
      "residual), DIR/summary.json and DIR/frames.png (gnuplot). See docs/mocap.md.\n"
      "Exit status: 0 success, 2 bad input.",
      softdob::Run);
}
