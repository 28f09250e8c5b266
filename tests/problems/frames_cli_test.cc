// softdob_frames end to end: a Motive export (Y-up, mm, 6 decimals, rigid bodies off the
// segment frames, dropped frames) with a rest recording and a controller log becomes the
// pipeline's log.csv (q against the truth, u by zero-order hold), fit.csv, summary.json
// (counts, calibration offsets) and the plot; bad input exits 2 naming file and line, with
// nothing written.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "problems/csv_table.h"
#include "problems/internal/gnuplot.h"
#include "problems/model_io.h"
#include "tests/estimation/cli_test_util.h"
#include "tests/problems/mocap_test_util.h"
#include "tests/test_matchers.h"

namespace softdob {
namespace {

using testing::CommandResult;
using testing::ReadText;
using testing::RunCommand;
using testing::SourcePath;

const std::string kModel = SourcePath("data/models/paper_simulation.yaml");

class FramesCliTest : public testing::CliTest {
 protected:
  void SetUp() override {
    testing::CliTest::SetUp();
    model_ = ReadModelFile(kModel);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> uni(-1, 1);
    offsets_.resize(4);  // rigid bodies glued anywhere on the segment ends (X_SkBk)
    for (int k = 1; k <= 3; ++k) {
      offsets_[k] = testing::Pose(0.4 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng)),
                                  0.02 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng)));
    }
    t_ = testing::Times(200, 100.0);
    q_ = testing::SmoothQ(model_, t_, 0.05);
    FrameRecording take = testing::RecordingFromQ(model_, t_, q_, testing::YUpBase(), offsets_);
    for (int k : {50, 51}) take.missing[k][2] = 1;               // 0.03 s gap: filled
    for (int k = 100; k < 115; ++k) take.missing[k][3] = 1;      // 0.16 s gap: dropped
    MotiveExportOptions o;
    o.format_version = "1.24";
    o.length_units = "Millimeters";
    o.parent_row = true;
    take_text_ = FormatMotiveCsv(take, o);
    std::ofstream(Path("take.csv")) << take_text_;
    const FrameRecording rest = testing::RecordingFromQ(
        model_, testing::Times(20, 100.0), Eigen::MatrixXd::Zero(20, model_.nq()), testing::YUpBase(), offsets_);
    std::ofstream(Path("rest.csv")) << FormatMotiveCsv(rest, o);
    std::ofstream(Path("map.yaml")) << "base: base\nsegments: [seg1, seg2, seg3]\n";
    // Controller log at 50 Hz for 0..1.5 s: u_j = i + 0.1 j at t_i = i / 50.
    std::ofstream u(Path("u.csv"));
    u.precision(17);
    u << "t,u0,u1,u2,u3,u4,u5\n";
    for (int i = 0; i <= 75; ++i) {
      u << i / 50.0;
      for (int j = 0; j < 6; ++j) u << "," << i + 0.1 * j;
      u << "\n";
    }
  }
  CommandResult Frames(const std::string& args) {
    return RunCommand(std::string(SOFTDOB_FRAMES_BIN) + " --model=" + kModel + " " + args, dir_);
  }
  Model model_;
  std::vector<RigidPose> offsets_;
  std::vector<double> t_;
  Eigen::MatrixXd q_;
  std::string take_text_;
};

TEST_F(FramesCliTest, MotiveExportToLog) {
  const CommandResult r = Frames("--input=" + Path("take.csv") + " --format=motive --rigid_bodies=" +
                                 Path("map.yaml") + " --max_interp=0.05 --inputs=" + Path("u.csv") +
                                 " --time_offset=0.005 --calibrate=" + Path("rest.csv") + " --out=" + Path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable log = ReadCsv(Path("out/log.csv"));
  EXPECT_EQ(log.columns, (std::vector<std::string>{"t", "q0", "q1", "q2", "q3", "q4", "q5", "u0", "u1",
                                                   "u2", "u3", "u4", "u5"}));
  // 200 frames: 15 dropped (the 0.16 s gap), 50 after the controller log's end (t + 0.005
  // > 1.5 s for t >= 1.5 s), 2 interpolated and kept.
  ASSERT_EQ(log.rows(), 135);
  const nlohmann::json s = nlohmann::json::parse(ReadText(Path("out/summary.json")));
  EXPECT_EQ(s["frames_read"], 200);
  EXPECT_EQ(s["frames_dropped"], 15);
  EXPECT_EQ(s["frames_interpolated"], 2);
  EXPECT_EQ(s["frames_outside_inputs"], 50);
  EXPECT_EQ(s["rows_written"], 135);
  EXPECT_NEAR(s["time_span_s"][1].get<double>(), 1.49, 1e-9);
  EXPECT_EQ(s["motive"]["length_units"], "Millimeters");
  for (int r = 0; r < log.rows(); ++r) {
    const int k = static_cast<int>(std::lround(log.data(r, 0) * 100));
    // The truth within 2e-6 m: 6-decimal quaternions carry ~1e-6 rad, i.e. 1e-7 m of q
    // (q = d theta, d = 0.1 m) in the take and again in the calibration; the interpolated
    // frames 50, 51 add the chord error 0.03^2 / 8 * 0.05 pi^2 = 5.6e-5 m.
    const double tol = (k == 50 || k == 51) ? 2e-4 : 2e-6;
    ASSERT_TRUE(testing::MatricesNear(log.data.row(r).segment(1, 6), q_.row(k), tol)) << "t " << log.data(r, 0);
    // ZOH: mocap t takes the command of the last controller sample at or before t + 0.005.
    const int i = static_cast<int>(std::floor((t_[k] + 0.005) * 50 + 1e-9));
    for (int j = 0; j < 6; ++j) ASSERT_EQ(log.data(r, 7 + j), i + 0.1 * j) << "t " << log.data(r, 0);
  }
  // The calibrated offsets are the rigid bodies' placements, inverted (X_BkSk = X_SkBk^-1).
  ASSERT_EQ(s["calibration"]["offsets"].size(), 3u);
  for (int k = 1; k <= 3; ++k) {
    const auto& j = s["calibration"]["offsets"][k - 1];
    const RigidPose expected = Inverse(offsets_[k]);
    const Eigen::Vector3d p(j["position_m"][0], j["position_m"][1], j["position_m"][2]);
    const Eigen::Quaterniond qk(j["quaternion_xyzw"][3].get<double>(), j["quaternion_xyzw"][0].get<double>(),
                                j["quaternion_xyzw"][1].get<double>(), j["quaternion_xyzw"][2].get<double>());
    EXPECT_LT((p - expected.position).norm(), 1e-6);
    EXPECT_LT(qk.angularDistance(expected.rotation), 1e-5);
    // The fit residual: at the 6-decimal rounding level in the median; the max is at the
    // interpolated frames (a body's world position interpolated linearly along its arc:
    // ~0.1 mm for a 0.03 s gap here).
    EXPECT_LT(s["segments"][k - 1]["position_error_m"]["median"].get<double>(), 2e-6);
    EXPECT_LT(s["segments"][k - 1]["position_error_m"]["max"].get<double>(), 5e-4);
    EXPECT_LT(s["segments"][k - 1]["twist_abs_rad"]["median"].get<double>(), 1e-5);
  }
  const CsvTable fit = ReadCsv(Path("out/fit.csv"));
  EXPECT_EQ(fit.columns.size(), 13u);
  EXPECT_EQ(fit.rows(), 135);
  // The plot (gnuplot): a missing gnuplot is a failure, not a skip (the tool would write no
  // plot and the check below would never run).
  ASSERT_TRUE(GnuplotAvailable())
      << "gnuplot is not installed (not on PATH): this test checks softdob_frames' frames.png, "
         "which needs it; scripts/install_deps.sh installs it (Debian gnuplot-nox)";
  ASSERT_TRUE(std::filesystem::exists(Path("out/frames.png")));
  // A PNG, not an empty file (catches a gnuplot run that failed after creating its output).
  EXPECT_EQ(ReadText(Path("out/frames.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

// Without --calibrate the rigid bodies' placements look like twist and a bad fit: the tool
// says so on stderr, and summary.json reports it.
TEST_F(FramesCliTest, UncalibratedOffsetsShowAsTwist) {
  const CommandResult r = Frames("--input=" + Path("take.csv") + " --format=motive --rigid_bodies=" +
                                 Path("map.yaml") + " --plots=false --out=" + Path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("twists about its backbone"), std::string::npos) << r.err;
  const nlohmann::json s = nlohmann::json::parse(ReadText(Path("out/summary.json")));
  EXPECT_EQ(s["rows_written"], 183);  // 200 - 17 incomplete (no --max_interp)
  EXPECT_TRUE(s["calibration"].is_null());
  double worst = 0;
  for (const auto& seg : s["segments"]) worst = std::max(worst, seg["twist_abs_rad"]["median"].get<double>());
  EXPECT_GT(worst, 0.05);
}

TEST_F(FramesCliTest, FramesFormat) {
  // The frames format, in S_0 (no e0), written with full precision.
  const FrameRecording take = testing::RecordingFromQ(model_, t_, q_, RigidPose{});
  std::ofstream f(Path("frames.csv"));
  f.precision(17);
  f << "t";
  for (int k = 1; k <= 3; ++k) {
    for (const char* c : {"x", "y", "z", "qx", "qy", "qz", "qw"}) f << ",e" << k << "_" << c;
  }
  f << "\n";
  for (int i = 0; i < take.samples(); ++i) {
    f << take.t[i];
    for (int k = 1; k <= 3; ++k) {
      const RigidPose& X = take.poses[i][k];
      f << "," << X.position.x() << "," << X.position.y() << "," << X.position.z();
      for (int c = 0; c < 4; ++c) f << "," << X.rotation.coeffs()[c];
    }
    f << "\n";
  }
  f.close();
  const CommandResult r = Frames("--input=" + Path("frames.csv") + " --format=frames --plots=false --out=" + Path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable log = ReadCsv(Path("out/log.csv"));
  ASSERT_EQ(log.rows(), 200);
  EXPECT_EQ(log.columns.size(), 7u);  // t, q0..q5: no u without --inputs
  // Full-precision frames: the exact round trip (1e-9, as in mocap_import_test).
  EXPECT_TRUE(testing::MatricesNear(log.data.rightCols(6), q_, 1e-9));
}

TEST_F(FramesCliTest, BadInputExits2NamingFileAndLineAndWritesNothing) {
  std::string euler = take_text_;
  euler.replace(euler.find("Rotation Type,Quaternion"), 24, "Rotation Type,YXZ");
  std::ofstream(Path("euler.csv")) << euler;
  std::ofstream(Path("map2.yaml")) << "base: base\nsegments: [seg1, seg2]\n";
  std::ofstream(Path("u5.csv")) << "t,u0,u1,u2,u3,u4\n0,1,2,3,4,5\n";
  const std::string motive = " --format=motive --rigid_bodies=" + Path("map.yaml") + " --out=" + Path("out");
  // One case per kind of source (a Motive file, a flag, the map, the controller log, a flag's
  // value): the readers' other errors are mocap_import_test's (each CLI run costs ~0.25 s
  // under the sanitizers).
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--input=" + Path("euler.csv") + motive, "euler.csv:1: column 16 (Rotation Type): rotations are Euler angles (YXZ)"},
      {"--input=" + Path("take.csv") + " --format=motive --out=" + Path("out"), "--rigid_bodies: --format=motive needs"},
      {"--input=" + Path("take.csv") + " --format=motive --rigid_bodies=" + Path("map2.yaml") + " --out=" + Path("out"),
       "map2.yaml:2: segments: expected 3 names"},
      {"--input=" + Path("take.csv") + motive + " --inputs=" + Path("u5.csv"), "u5.csv:1: u0..: expected 6 columns"},
      {"--input=" + Path("take.csv") + motive + " --calibrate=" + Path("rest.csv") + " --calibration_q=0,0", "--calibration_q: expected 6 values, got 2"},
  };
  for (const auto& [args, message] : cases) {
    const CommandResult r = Frames(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(Path("out/log.csv"))) << args;
    EXPECT_FALSE(std::filesystem::exists(Path("out/summary.json"))) << args;
  }
}

}  // namespace
}  // namespace softdob
