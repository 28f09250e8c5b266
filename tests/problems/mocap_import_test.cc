// Motion capture in (problems/mocap_import.h): hand-written Motive exports of the 1.2x
// header variants, round trips from known q through both file formats, noise scaling,
// dropped frames, calibration, twist, the zero-order hold, and every bad-input class with
// the file, line and column it must name.

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <sstream>

#include "problems/inverse_map.h"
#include "problems/mocap_import.h"
#include "problems/model_io.h"
#include "tests/problems/mocap_test_util.h"
#include "tests/problems/test_models.h"

namespace softdob {
namespace {

using testing::MatricesNear;

// One segment, L0 = d = 0.1 m: the hand-written fixtures' robot.
Model OneSegment() {
  return ParseModel(
      "name: one_segment\nsegments:\n  - {rest_length: 0.1, radius: 0.1, mass: 0.1}\n"
      "stiffness: {scalar: 3}\ndamping: {scalar: 3}\nactuation: {model: paired_torques}\n",
      "one_segment.yaml");
}

const RigidBodyMap kOneMap{"base", {"tip"}};

// Motive 1.23, Z-up, metres, base at the origin. Row 0: straight (tip 0.1 m up). Row 1:
// bent 90 deg toward -x (dx = d pi/2 = 0.15707963 m): R = rotation by -90 deg about y,
// quaternion (0, -sin 45, 0, cos 45), t = L0 (2/pi) (-1, 0, 1) = (-0.0636620, 0, 0.0636620)
// (pcc_segment.h). Row 2: the tip dropped (blank cells). Each body has a Mean Marker Error
// column, and an unlabelled marker follows: all ignored.
const char kZUpMeters[] =
    "Format Version,1.23,Take Name,bend,Capture Frame Rate,100.000000,Export Frame Rate,"
    "100.000000,Capture Start Time,2026-01-01 12.00.00.000 PM,Total Frames in Take,3,Total "
    "Exported Frames,3,Rotation Type,Quaternion,Length Units,Meters,Coordinate Space,Global\n"
    "\n"
    ",Type,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,"
    "Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,"
    "Marker,Marker,Marker\n"
    ",Name,base,base,base,base,base,base,base,base,tip,tip,tip,tip,tip,tip,tip,tip,"
    "Unlabeled 1000,Unlabeled 1000,Unlabeled 1000\n"
    ",ID,1,1,1,1,1,1,1,1,2,2,2,2,2,2,2,2,1000,1000,1000\n"
    ",,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error,"
    "Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error,"
    "Position,Position,Position\n"
    "Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,,X,Y,Z,W,X,Y,Z,,X,Y,Z\n"
    "0,0.000000,0,0,0,1,0,0,0,0.0001,0,0,0,1,0,0,0.1,0.0002,0.3,0.2,0.1\n"
    "1,0.010000,0,0,0,1,0,0,0,0.0001,0,-0.7071068,0,0.7071068,-0.0636620,0,0.0636620,0.0002,,,\n"
    "2,0.020000,0,0,0,1,0,0,0,0.0001,,,,,,,,,0.3,0.2,0.1\n";

// The same take as Motive 1.25 writes it Y-up in millimetres, with a Parent row and a
// TimeCode column, CRLF line ends and the base 0.5, 1, -0.2 m off the origin. World =
// R_x(-90 deg) S_0: (x, y, z) -> (x, z, -y); the base's quaternion (-sin 45, 0, 0, cos 45),
// the bent tip's R_x(-90) R_y(-90) = (-0.5, -0.5, 0.5, 0.5).
const char kYUpMillimeters[] =
    "Format Version,1.25,Take Name,bend,Take Notes,,Capture Frame Rate,100.000000,Export Frame "
    "Rate,100.000000,Capture Start Time,2026-01-01 12.00.00.000 PM,Capture Start Frame,0,Total "
    "Frames in Take,3,Total Exported Frames,3,Rotation Type,Quaternion,Length Units,Millimeters,"
    "Coordinate Space,Global\r\n"
    "\r\n"
    ",Type,,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,"
    "Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body\r\n"
    ",Name,,base,base,base,base,base,base,base,tip,tip,tip,tip,tip,tip,tip\r\n"
    ",ID,,1,1,1,1,1,1,1,2,2,2,2,2,2,2\r\n"
    ",Parent,,,,,,,,,,,,,,,\r\n"
    ",,,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,"
    "Rotation,Rotation,Rotation,Rotation,Position,Position,Position\r\n"
    "Frame,Time (Seconds),TimeCode,X,Y,Z,W,X,Y,Z,X,Y,Z,W,X,Y,Z\r\n"
    "0,0.000000,00:00:00:00,-0.7071068,0,0,0.7071068,500,1000,-200,"
    "-0.7071068,0,0,0.7071068,500,1100,-200\r\n"
    "1,0.010000,00:00:00:00,-0.7071068,0,0,0.7071068,500,1000,-200,"
    "-0.5,-0.5,0.5,0.5,436.338023,1063.661977,-200\r\n"
    "2,0.020000,00:00:00:01,-0.7071068,0,0,0.7071068,500,1000,-200,,,,,,,\r\n";

// q of the fixtures' rows 0 and 1 (row 2 is incomplete).
void ExpectFixtureQ(const FrameRecording& r) {
  const Model model = OneSegment();
  ASSERT_EQ(r.samples(), 3);
  EXPECT_NEAR(r.t[1], 0.01, 1e-12);
  EXPECT_TRUE(r.Complete(0) && r.Complete(1));
  EXPECT_FALSE(r.Complete(2));
  EXPECT_EQ(r.missing[2][0], 0);  // only the tip was dropped
  // 7-decimal quaternions and positions: angle errors ~1e-7 rad (dx = d theta: 1e-8 m)
  // and positions 5e-8 m; 1e-6 m is a 10x margin.
  EXPECT_TRUE(MatricesNear(FitFrameSet(model, r.poses[0]).q, Eigen::Vector2d(0, 0), 1e-6));
  const FrameFit bent = FitFrameSet(model, r.poses[1]);
  EXPECT_TRUE(MatricesNear(bent.q, Eigen::Vector2d(0.1 * M_PI / 2, 0), 1e-6));
  EXPECT_LT(bent.position_error[0], 1e-6);
  EXPECT_NEAR(bent.twist[0], 0.0, 1e-6);
}

TEST(MotiveImport, HandWrittenZUpMetersExport) {
  const FrameRecording r = ParseMotiveCsv(kZUpMeters, "bend.csv", kOneMap);
  EXPECT_EQ(r.header.format_version, "1.23");
  EXPECT_EQ(r.header.capture_frame_rate, 100.0);
  EXPECT_EQ(r.header.length_scale, 1.0);
  EXPECT_EQ(r.lines, (std::vector<int>{8, 9, 10}));
  ExpectFixtureQ(r);
}

TEST(MotiveImport, HandWrittenYUpMillimetersExportWithParentAndTimeCode) {
  // With a UTF-8 byte-order mark, as a spreadsheet re-saving the file on Windows writes it.
  const FrameRecording r = ParseMotiveCsv(std::string("\xEF\xBB\xBF") + kYUpMillimeters, "bend.csv", kOneMap);
  EXPECT_EQ(r.header.format_version, "1.25");
  EXPECT_EQ(r.header.length_scale, 1e-3);
  // Millimetres to metres (catches a missed unit: 500 m).
  EXPECT_TRUE(MatricesNear(r.poses[0][0].position, Eigen::Vector3d(0.5, 1.0, -0.2), 1e-12));
  ExpectFixtureQ(r);
}

// Every 1.22..1.25 variant (Parent row or not, TimeCode or not), m / cm / mm, Y-up and
// Z-up: a bent 3-segment trajectory written with 17 decimals reads back to q within 1e-9
// (the closed form plus Gauss-Newton on reachable frames is exact to round-off,
// inverse_map_test; 1e-9 leaves room for the unit conversion's rounding).
TEST(MotiveImport, RoundTripFromKnownQAcrossVariants) {
  const Model model = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml");
  const std::vector<double> t = testing::Times(20, 100.0);
  const Eigen::MatrixXd q = testing::SmoothQ(model, t, 0.08);  // up to ~0.8 rad per segment
  int variant = 0;
  for (const char* version : {"1.22", "1.23", "1.24", "1.25"}) {
    for (const char* units : {"Meters", "Centimeters", "Millimeters"}) {
      const bool y_up = variant % 2 == 0;
      const FrameRecording truth = testing::RecordingFromQ(
          model, t, q, y_up ? testing::YUpBase() : RigidPose{});
      MotiveExportOptions o;
      o.format_version = version;
      o.length_units = units;
      o.decimals = 17;
      o.parent_row = variant % 3 == 1 || std::string(version) == "1.25";
      o.timecode = variant % 4 >= 2;
      ++variant;
      const FrameRecording r = ParseMotiveCsv(FormatMotiveCsv(truth, o), "take.csv", testing::MapFor(truth));
      ASSERT_EQ(r.samples(), 20);
      for (int k = 0; k < r.samples(); ++k) {
        const FrameFit fit = FitFrameSet(model, r.poses[k]);
        ASSERT_TRUE(MatricesNear(fit.q, q.row(k).transpose(), 1e-9)) << version << " " << units << " row " << k;
        for (double e : fit.position_error) ASSERT_LT(e, 1e-9);
      }
    }
  }
}

// The frames format, quaternion and rotation-matrix columns, with and without e0: the
// same round trip (with elongation, so dL is checked too).
TEST(FramesImport, RoundTripFromKnownQ) {
  const Model model = testing::MakeTestModel(3, true);
  const std::vector<double> t = testing::Times(10, 100.0);
  const Eigen::MatrixXd q = testing::SmoothQ(model, t, 0.05);
  const FrameRecording truth = testing::RecordingFromQ(model, t, q, testing::YUpBase());
  for (bool matrix : {false, true}) {
    for (int first : {0, 1}) {
      std::ostringstream s;
      s.precision(17);
      s << "# frames in S_0 (e0 given: any world)\nt";
      for (int k = first; k <= 3; ++k) {
        const std::string e = std::string("e").append(std::to_string(k)).append("_");
        s << "," << e << "x," << e << "y," << e << "z";
        if (matrix) for (const char* c : {"R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33"}) s << "," << e << c;
        else s << "," << e << "qx," << e << "qy," << e << "qz," << e << "qw";
      }
      s << "\n";
      for (int i = 0; i < 10; ++i) {
        s << t[i];
        for (int k = first; k <= 3; ++k) {
          // Without e0 the frames must already be in S_0.
          const RigidPose X = first == 0 ? truth.poses[i][k] : Compose(Inverse(truth.poses[i][0]), truth.poses[i][k]);
          s << "," << X.position.x() << "," << X.position.y() << "," << X.position.z();
          const Eigen::Matrix3d R = X.rotation.toRotationMatrix();
          if (matrix) for (int e = 0; e < 9; ++e) s << "," << R(e / 3, e % 3);
          else for (int c = 0; c < 4; ++c) s << "," << X.rotation.coeffs()[c];
        }
        s << "\n";
      }
      const FrameRecording r = ParseFramesCsv(s.str(), "frames.csv", 3);
      ASSERT_EQ(r.samples(), 10);
      for (int i = 0; i < 10; ++i) {
        ASSERT_TRUE(MatricesNear(FitFrameSet(model, r.poses[i]).q, q.row(i).transpose(), 1e-9))
            << "matrix " << matrix << " e0 " << (first == 0) << " row " << i;
      }
    }
  }
}

// Mocap noise (0.2 mm, 0.2 deg per body, seeded) and ten times that: the error of q grows
// about linearly (ratio 5..20 for 10x, as in inverse_map_test), the fit's position residual
// too, and at lab levels q stays sub-millimetre.
TEST(MocapFit, ErrorGrowsLinearlyWithNoise) {
  const Model model = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml");
  const std::vector<double> t = testing::Times(40, 10.0);
  const Eigen::MatrixXd q = testing::SmoothQ(model, t, 0.08);
  const FrameRecording truth = testing::RecordingFromQ(model, t, q, testing::YUpBase());
  std::mt19937_64 rng(20);
  std::normal_distribution<double> normal;
  double rms[2] = {0, 0}, residual[2] = {0, 0};
  for (int level = 0; level < 2; ++level) {
    const double sp = 2e-4 * (level ? 10 : 1), sr = 0.2 * M_PI / 180 * (level ? 10 : 1);
    for (int k = 0; k < truth.samples(); ++k) {
      std::vector<RigidPose> noisy = truth.poses[k];
      for (RigidPose& X : noisy) {
        X.position += sp * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        const Eigen::Vector3d w = sr * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        X.rotation = X.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()));
      }
      const FrameFit fit = FitFrameSet(model, noisy);
      rms[level] += (fit.q - q.row(k).transpose()).squaredNorm() / (q.size());
      for (double e : fit.position_error) residual[level] += e / (3.0 * truth.samples());
    }
    rms[level] = std::sqrt(rms[level]);
  }
  EXPECT_LT(rms[0], 1e-3);  // [m]
  EXPECT_GT(rms[1] / rms[0], 5.0) << rms[0] << " " << rms[1];
  EXPECT_LT(rms[1] / rms[0], 20.0) << rms[0] << " " << rms[1];
  EXPECT_GT(residual[1] / residual[0], 5.0);
  EXPECT_LT(residual[1] / residual[0], 20.0);
}

// Twist about the backbone: a rigid body turned by psi about segment 2's end axis gives
// twist psi there and -psi on segment 3 (its base is that body), 0 on segment 1; the
// swing-twist split is exact.
TEST(MocapFit, ReportsTwistPccCannotRepresent) {
  const Model model = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml");
  const Eigen::MatrixXd q = testing::SmoothQ(model, {0.3}, 0.06);
  std::vector<RigidPose> offsets(4);
  const double psi = 0.2;
  offsets[2] = testing::Pose(Eigen::Vector3d(0, 0, psi), Eigen::Vector3d::Zero());
  const FrameRecording r = testing::RecordingFromQ(model, {0.3}, q, testing::YUpBase(), offsets);
  const FrameFit fit = FitFrameSet(model, r.poses[0]);
  EXPECT_NEAR(fit.twist[0], 0.0, 1e-12);
  EXPECT_NEAR(fit.twist[1], psi, 1e-12);
  EXPECT_NEAR(fit.twist[2], -psi, 1e-12);
  EXPECT_LT(fit.position_error[0], 1e-12);
  EXPECT_GT(fit.rotation_error[1], 0.1);  // the twist is left over after the fit
}

// Rigid bodies placed anywhere on their segments (random offsets X_SkBk): calibrated at a
// known posture (straight, and bent), the round trip is exact again; uncalibrated it is not.
TEST(MocapFit, CalibrationRemovesRigidBodyOffsets) {
  const Model model = testing::MakeTestModel(3, true);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::vector<RigidPose> offsets(4);
  for (int k = 1; k <= 3; ++k) {
    offsets[k] = testing::Pose(0.5 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng)),
                               0.03 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng)));
  }
  const std::vector<double> t = testing::Times(10, 100.0);
  const Eigen::MatrixXd q = testing::SmoothQ(model, t, 0.04);
  const FrameRecording run = testing::RecordingFromQ(model, t, q, testing::YUpBase(), offsets);
  for (bool straight : {true, false}) {
    const Eigen::MatrixXd q_rest = straight ? Eigen::MatrixXd::Zero(4, model.nq())
                                            : Eigen::MatrixXd(q.topRows(1).replicate(4, 1));
    FrameRecording rest = testing::RecordingFromQ(model, {0, 0.01, 0.02, 0.03}, q_rest,
                                                  testing::YUpBase(), offsets);
    // q and -q in one rest take (Motive may write either): summed without aligning their
    // signs first, two of four flipped would cancel to a zero quaternion.
    for (int k = 1; k <= 3; ++k) {
      rest.poses[1][k].rotation.coeffs() *= -1;
      rest.poses[2][k].rotation.coeffs() *= -1;
    }
    const FrameCalibration cal = CalibrateFrames(model, rest, q_rest.row(0).transpose());
    EXPECT_EQ(cal.samples, 4);
    for (int k = 1; k <= 3; ++k) EXPECT_LT(cal.position_spread[k], 1e-12);
    for (int k = 0; k < 10; ++k) {
      ASSERT_TRUE(MatricesNear(FitFrameSet(model, run.poses[k], cal).q, q.row(k).transpose(), 1e-9));
    }
  }
  EXPECT_GT((FitFrameSet(model, run.poses[5]).q - q.row(5).transpose()).norm(), 1e-2);
}

// Dropped frames: body 2 misses 2 frames (a 0.03 s gap), body 1 misses 10 (0.11 s), the
// base the first frame. max_interp 0: all 13 rows dropped; 0.05 s: the short gap is filled
// by slerp / lerp of its neighbours, the long one and the leading frame stay dropped.
TEST(MocapGaps, DropsOrInterpolatesByGapLength) {
  const Model model = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml");
  const std::vector<double> t = testing::Times(40, 100.0);
  const Eigen::MatrixXd q = testing::SmoothQ(model, t, 0.02);
  FrameRecording truth = testing::RecordingFromQ(model, t, q, testing::YUpBase());
  for (int k : {5, 6}) truth.missing[k][2] = 1;
  for (int k = 20; k < 30; ++k) truth.missing[k][1] = 1;
  truth.missing[0][0] = 1;
  // Motive may write q or -q (the same rotation); the fill must take the shorter arc.
  truth.poses[7][2].rotation.coeffs() *= -1;
  MotiveExportOptions o;
  o.decimals = 17;
  const std::string text = FormatMotiveCsv(truth, o);
  FrameRecording drop = ParseMotiveCsv(text, "gaps.csv", testing::MapFor(truth));
  GapFillStats s = FillDroppedFrames(0.0, &drop);
  EXPECT_EQ(s.read, 40);
  EXPECT_EQ(s.dropped, 13);
  EXPECT_EQ(s.interpolated, 0);
  EXPECT_NEAR(s.longest_gap, 0.11, 1e-12);
  FrameRecording fill = ParseMotiveCsv(text, "gaps.csv", testing::MapFor(truth));
  s = FillDroppedFrames(0.05, &fill);
  EXPECT_EQ(s.dropped, 11);
  EXPECT_EQ(s.interpolated, 2);
  ASSERT_TRUE(fill.Complete(5) && fill.Complete(6) && !fill.Complete(25) && !fill.Complete(0));
  // Sample 5 is 1/3 of the way from 4 to 7.
  const RigidPose& A = fill.poses[4][2];
  const RigidPose& B = fill.poses[7][2];
  EXPECT_TRUE(MatricesNear(fill.poses[5][2].position, (2 * A.position + B.position) / 3, 1e-14));
  EXPECT_LT(fill.poses[5][2].rotation.angularDistance(A.rotation.slerp(1.0 / 3, B.rotation)), 1e-12);
  // The interpolated q is close to the truth: chord error <= gap^2 / 8 max|q''| with q''
  // ~ 0.02 m * pi^2 (0.5 Hz): 0.03^2 / 8 * 0.2 = 2.2e-5 m; 1e-4 m for the nonlinear map.
  EXPECT_TRUE(MatricesNear(FitFrameSet(model, fill.poses[5]).q, q.row(5).transpose(), 1e-4));
  EXPECT_FALSE(MatricesNear(FitFrameSet(model, fill.poses[5]).q, q.row(5).transpose(), 1e-9));
}

// A twin's frame table (S_0 frames, x y z qx qy qz qw per end) as the Motive export the
// MuJoCo twin writes (Y-up, mm, 6 decimals) and its rigid-body map: read back, the q of
// the frames within 2e-6 m (6-decimal quaternions: ~1e-6 rad, q = d theta ~ 1e-7 m).
TEST(MotiveImport, TwinFrameTableExportReadsBack) {
  const Model model = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml");
  const std::vector<double> t = testing::Times(30, 100.0);
  const Eigen::MatrixXd q = testing::SmoothQ(model, t, 0.05);
  const FrameRecording s0 = testing::RecordingFromQ(model, t, q, RigidPose{});
  Eigen::MatrixXd table(30, 21);
  for (int i = 0; i < 30; ++i) {
    for (int k = 1; k <= 3; ++k) {
      const RigidPose& X = s0.poses[i][k];
      table.row(i).segment<7>(7 * (k - 1)) << X.position.transpose(), X.rotation.coeffs().transpose();
    }
  }
  const Eigen::VectorXd tv = Eigen::Map<const Eigen::VectorXd>(t.data(), 30);
  MotiveExportOptions o;
  o.length_units = "Millimeters";
  const std::string text = FormatMotiveCsv(RecordingFromFrameTable(tv, table, testing::YUpBase()), o);
  const RigidBodyMap map = ParseRigidBodyMap(FrameTableRigidBodyMap(3), "rigid_bodies.yaml", 3);
  EXPECT_EQ(map.segments, (std::vector<std::string>{"segment1", "segment2", "segment3"}));
  const FrameRecording r = ParseMotiveCsv(text, "run_motive.csv", map);
  ASSERT_EQ(r.samples(), 30);
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(MatricesNear(FitFrameSet(model, r.poses[i]).q, q.row(i).transpose(), 2e-6)) << i;
  }
}

TEST(ControllerLog, ZeroOrderHoldWithOffset) {
  const Eigen::VectorXd t_u = (Eigen::VectorXd(3) << 0.0, 0.1, 0.2).finished();
  const Eigen::MatrixXd u = (Eigen::MatrixXd(3, 2) << 1, -1, 2, -2, 3, -3).finished();
  std::vector<char> valid;
  const std::vector<double> times = {-0.01, 0.0, 0.05, 0.1, 0.199, 0.2, 0.25};
  Eigen::MatrixXd held = ZeroOrderHold(t_u, u, times, 0.0, &valid);
  EXPECT_EQ(valid, (std::vector<char>{0, 1, 1, 1, 1, 1, 0}));
  EXPECT_TRUE(MatricesNear(held.col(0), (Eigen::VectorXd(7) << 0, 1, 1, 2, 2, 3, 0).finished(), 0));
  EXPECT_TRUE(MatricesNear(held.col(1), -held.col(0), 0));
  // Controller clock 0.05 s ahead: mocap 0.05 s sees the command of 0.1 s.
  held = ZeroOrderHold(t_u, u, times, 0.05, &valid);
  EXPECT_EQ(valid, (std::vector<char>{1, 1, 1, 1, 0, 0, 0}));
  EXPECT_TRUE(MatricesNear(held.col(0), (Eigen::VectorXd(7) << 1, 1, 2, 2, 0, 0, 0).finished(), 0));
}

// Two clocks stamping one instant differ by their text's rounding (Motive writes 6
// decimals): a frame up to 1 us before a command's stamp takes that command, not the one
// before it, a whole sample late. Half a decimal of 6 (5e-7 s) is the worst rounding; 3 us
// is a real difference and keeps the command in force before it.
TEST(ControllerLog, ZeroOrderHoldIgnoresTheClocksTextRounding) {
  const Eigen::VectorXd t_u = (Eigen::VectorXd(3) << 0.0, 0.01, 0.02).finished();
  const Eigen::MatrixXd u = (Eigen::MatrixXd(3, 1) << 1, 2, 3).finished();
  std::vector<char> valid;
  const std::vector<double> times = {-5e-7, 0.01 - 5e-7, 0.01 - 3e-6, 0.02 - 1e-14, 0.02 + 5e-7,
                                     0.02 + 3e-6};
  const Eigen::MatrixXd held = ZeroOrderHold(t_u, u, times, 0.0, &valid);
  EXPECT_EQ(valid, (std::vector<char>{1, 1, 1, 1, 1, 0}));
  EXPECT_TRUE(MatricesNear(held.col(0), (Eigen::VectorXd(6) << 1, 2, 1, 3, 3, 0).finished(), 0));
}

// ------------------------------------------------------------------ bad input

// Runs f, which must throw InputError naming `file`, `line` and a field containing `field`,
// with `message` in what().
void ExpectInputError(const std::function<void()>& f, const std::string& file, int line,
                      const std::string& field, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.field().find(field), std::string::npos) << "field '" << e.field() << "': " << e.what();
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

// kZUpMeters with `from` replaced by `to` (once).
std::string Edited(const std::string& from, const std::string& to) {
  std::string s = kZUpMeters;
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

TEST(MotiveImportErrors, NamesFileLineAndColumn) {
  auto parse = [](const std::string& text, RigidBodyMap map = kOneMap) {
    return [text, map] { ParseMotiveCsv(text, "take.csv", map); };
  };
  ExpectInputError(parse("t,e1_x\n0,1\n"), "take.csv", 1, "column 1", "not an OptiTrack Motive CSV export");
  ExpectInputError(parse(Edited("Rotation Type,Quaternion", "Rotation Type,XYZ")), "take.csv", 1,
                   "column 16 (Rotation Type)", "Euler angles (XYZ)");
  ExpectInputError(parse(Edited("Length Units,Meters", "Length Units,Inches")), "take.csv", 1,
                   "Length Units", "unknown unit 'Inches'");
  ExpectInputError(parse(kZUpMeters, {"base", {"arm"}}), "take.csv", 4, "Name",
                   "no rigid body 'arm' (segments[0] in the rigid-body map); the export's rigid bodies: base, tip");
  // A data row one cell short (its last marker cell lost).
  ExpectInputError(parse(Edited("0.0002,0.3,0.2,0.1\n", "0.0002,0.3,0.2\n")), "take.csv", 8,
                   "column 21", "expected 21 cells");
  ExpectInputError(parse(Edited("0,0,0,1,0,0,0.1", "0,0,0,2,0,0,0.1")), "take.csv", 8,
                   "column 11 (tip Rotation X..W)", "norm 2");
  ExpectInputError(parse(Edited("2,0.020000", "2,0.010000")), "take.csv", 10,
                   "column 2 (Time (Seconds))", "time 0.01 s is equal to the previous row's");
  ExpectInputError(parse(Edited("0,-0.7071068,0,0.7071068,-0.0636620", "0,-0.7071068,0,0.7071068,abc")),
                   "take.csv", 9, "column 15 (tip Position X)", "not a number: 'abc'");
  // Euler export columns (no W) even when Rotation Type is missing from the header.
  std::string euler = Edited(",Rotation Type,Quaternion", "");
  for (int i = 0; i < 2; ++i) euler = std::string(euler).replace(euler.find("Rotation,Rotation,Rotation,Rotation,"), 36, "Rotation,Rotation,Rotation,Other,");
  ExpectInputError(parse(euler), "take.csv", 7, "rigid body 'base'", "no Rotation W column (an Euler export?");
  ExpectInputError(parse(Edited("Frame,Time (Seconds)", "Frame,Seconds")), "take.csv", 7, "column 2",
                   "no 'Time (Seconds)' column");
  ExpectInputError(parse(Edited(",Type,", ",Kind,")), "take.csv", 7, "", "no 'Type' header row");
  ExpectInputError(parse(Edited("Frame,Time (Seconds)", "Frames,Time (Seconds)")), "take.csv", 8, "column 1",
                   "a data row before the 'Frame,Time (Seconds),...' header row");
}

TEST(FramesImportErrors, NamesFileLineAndColumn) {
  auto parse = [](const std::string& text, int n = 1) {
    return [text, n] { ParseFramesCsv(text, "frames.csv", n); };
  };
  const std::string header = "t,e1_x,e1_y,e1_z,e1_qx,e1_qy,e1_qz,e1_qw\n";
  EXPECT_NO_THROW(ParseFramesCsv(header + "0,0,0,0.1,0,0,0,1\n", "frames.csv", 1));
  ExpectInputError(parse("# a comment\nt,e1_x,e1_y,e1_qx,e1_qy,e1_qz,e1_qw\n0,0,0,0,0,0,1\n"), "frames.csv", 2,
                   "e1_z", "required column is missing");
  ExpectInputError(parse(header + "0,0,0,0.1,0,0,0,1\n0.01,0,0,0.1,0.1,0,0,1\n"), "frames.csv", 3,
                   "e1_qx..e1_qw", "has norm 1.00499");
  ExpectInputError(parse(header + "0,0,0,0.1,0,0,0,1\n0,0,0,0.1,0,0,0,1\n"), "frames.csv", 3, "t",
                   "time 0 s is equal to the previous row's");
  ExpectInputError(parse(header + "0,0,0,0.1,0,0,0,1\n", 2), "frames.csv", 1, "e2_x", "required column is missing");
  ExpectInputError(parse("t,e1_x,e1_y,e1_z,e1_qx,e1_qy,e1_qz,e1_qw,e2_x\n0,0,0,0.1,0,0,0,1,0\n"), "frames.csv", 1,
                   "e2_x", "frame e2 but the model has 1 segments");
  ExpectInputError(parse("t,e1_x,e1_y,e1_z,e1_R11,e1_R12,e1_R13,e1_R21,e1_R22,e1_R23,e1_R31,e1_R32,e1_R33\n"
                         "0,0,0,0.1,1,0,0,0,1,0,0,0,-1\n"), "frames.csv", 2, "e1_R11..e1_R33", "not a rotation matrix");
  ExpectInputError(parse(header + "0,0,0,0.1,0,0,0\n"), "frames.csv", 2, "", "expected 8 cells, got 7");
  ExpectInputError(parse(kZUpMeters), "frames.csv", 1, "column 1", "an OptiTrack Motive export, not a frames CSV");
}

TEST(RigidBodyMapErrors, NamesFileLineAndField) {
  const RigidBodyMap m = ParseRigidBodyMap("base: plate\nsegments: [a, b, c]\n", "map.yaml", 3);
  EXPECT_EQ(m.base, "plate");
  EXPECT_EQ(m.segments, (std::vector<std::string>{"a", "b", "c"}));
  auto parse = [](const std::string& text) { return [text] { ParseRigidBodyMap(text, "map.yaml", 3); }; };
  ExpectInputError(parse("segments: [a, b, c]\n"), "map.yaml", 1, "base", "required field is missing");
  ExpectInputError(parse("base: plate\nsegments: [a, b]\n"), "map.yaml", 2, "segments", "expected 3 names");
  ExpectInputError(parse("base: plate\nsegments:\n  - a\n  - plate\n  - c\n"), "map.yaml", 4, "segments[1]",
                   "'plate' is named twice");
  ExpectInputError(parse("base: [plate\n"), "map.yaml", 2, "", "YAML syntax error");
}

}  // namespace
}  // namespace softdob
