#ifndef SOFTDOB_PROBLEMS_MOCAP_IMPORT_H_
#define SOFTDOB_PROBLEMS_MOCAP_IMPORT_H_

// Motion capture in: OptiTrack Motive CSV exports and plain frame logs to PCC coordinates
// q (docs/mocap.md). A recording holds, per sample, the world pose X_WB of n + 1 tracked
// bodies: body 0 the base, body k = 1..n the end of segment k (base to tip). Everything
// here is SI (m, s, rad); Motive's Length Units are converted when the file is read.
//
// From poses to q (FitFrameSet): each body's pose is taken relative to the base body,
//     X_S0Sk = (X_WB0 X_B0S0)^-1 X_WBk X_BkSk,
// with the calibrated offsets X_BkSk (identity when uncalibrated; X_B0S0 is the identity by
// convention: the base rigid body defines S_0), so the world's axes (Y-up, Z-up) drop out,
// and the frames S_0..S_n go to InvertFrames (inverse_map.h). Quaternions are (x, y, z, w)
// in files, as Motive writes them, and Eigen::Quaterniond inside.
//
// Errors in files are InputError (errors.h) naming file, line and column; programmer
// errors (sizes) are CHECKs.

#include <string>
#include <vector>

#include "problems/eigen_types.h"
#include "problems/errors.h"
#include "problems/robot_model.h"

namespace softdob {

// A rigid pose X_AB: orientation of B in A and position of B's origin in A [m].
struct RigidPose {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// X_AB * X_BC.
RigidPose Compose(const RigidPose& X_AB, const RigidPose& X_BC);
// X_AB^-1 = X_BA.
RigidPose Inverse(const RigidPose& X_AB);

// Which Motive rigid bodies are the robot's frames (MAP.yaml):
//   base: base_plate          # the rigid body on the robot's base (defines S_0)
//   segments: [s1, s2, s3]    # one per segment, base to tip, on each segment's end
struct RigidBodyMap {
  std::string base;
  std::vector<std::string> segments;
};
// Throws InputError (file, line, field) on a missing file, YAML syntax, a missing or
// empty name, a duplicate name, or `expected_segments` >= 0 names not matching.
RigidBodyMap ReadRigidBodyMap(const std::string& path, int expected_segments = -1);
RigidBodyMap ParseRigidBodyMap(const std::string& yaml, const std::string& name,
                               int expected_segments = -1);

// The first row of a Motive export (key/value pairs), as far as the import uses it.
struct MotiveHeader {
  std::string format_version;     // "1.23"
  double capture_frame_rate = 0;  // [Hz], 0 when absent
  std::string rotation_type;      // "Quaternion" (Euler exports are refused)
  std::string length_units;       // "Meters", "Centimeters" or "Millimeters"
  double length_scale = 1.0;      // [m per file unit]
  std::string coordinate_space;   // "Global" (or "Local")
};

// Samples of n + 1 bodies. A body's pose at a sample is either measured, interpolated
// (FillDroppedFrames) or missing (a blank cell in the file: a dropped frame).
struct FrameRecording {
  std::string path;               // for messages
  std::string format;             // "motive" or "frames"
  MotiveHeader header;            // format "motive" only
  std::vector<std::string> body_names;  // n + 1: base, segment 1..n
  std::vector<int> lines;         // per sample: 1-based file line
  std::vector<double> t;          // per sample [s], strictly increasing
  std::vector<std::vector<RigidPose>> poses;  // [sample][body], X_WB (identity when missing)
  std::vector<std::vector<char>> missing;     // [sample][body]: 1 when not measured
  std::vector<char> interpolated;             // per sample: 1 when a body was filled in
  int samples() const { return static_cast<int>(t.size()); }
  int bodies() const { return static_cast<int>(body_names.size()); }
  // Whether every body of sample k has a pose (measured or interpolated).
  bool Complete(int k) const;
};

// Motive CSV export, format 1.2x (docs/mocap.md, Motive exports). Throws InputError
// naming file, line and column when: the first row does not start with "Format Version"
// (not a Motive export); Rotation Type is not Quaternion (an Euler export); Length Units
// is not m, cm or mm; the Type / Name / group (Rotation, Position) / axis (Frame, Time
// (Seconds), X, Y, ...) header rows are missing or a data row comes before them; a rigid body of `map` is absent or its 7 columns incomplete; a
// data row has a different number of cells than the header; a cell is not a number; a
// quaternion's norm differs from 1 by more than kMaxQuaternionNormError; or time is not
// strictly increasing. Marker columns (rigid body markers, labelled and unlabelled
// markers, marker errors) are ignored; blank rigid-body cells mark the body missing.
FrameRecording ReadMotiveCsv(const std::string& path, const RigidBodyMap& map);
FrameRecording ParseMotiveCsv(const std::string& text, const std::string& name,
                              const RigidBodyMap& map);

// Writing a Motive export (for tests, benchmarks and the twins, which play a lab's mocap).
struct MotiveExportOptions {
  std::string format_version = "1.23";
  std::string length_units = "Meters";  // or Centimeters, Millimeters
  int decimals = 6;                     // Motive's; 17 for an exact round trip
  double frame_rate = 100.0;            // [Hz], written as Capture / Export Frame Rate
  bool parent_row = false;              // a ",Parent,..." header row
  bool timecode = false;                // a TimeCode column after Time (Seconds)
  bool markers = true;                  // each body's Mean Marker Error column and one
                                        // unlabelled marker (the reader ignores both)
};
// Rows are r's samples; a missing pose is written as blank cells. Bodies are named
// r.body_names, positions converted from m to length_units.
std::string FormatMotiveCsv(const FrameRecording& r, const MotiveExportOptions& options = {});
// Atomic write (csv_table.h's WriteFileAtomic).
void WriteMotiveCsv(const std::string& path, const FrameRecording& r,
                    const MotiveExportOptions& options = {});

// A twin's frame table (samples x 7 n: per segment end x, y, z [m], qx, qy, qz, qw, in
// S_0; MujocoFrameTable's columns after t) as a lab's tracker would see it: rigid bodies
// "base" on S_0 and "segment1".."segmentN" on the segment ends, in a world where S_0 sits
// at X_WS0. CHECKs frames.cols() = 7 n, n >= 1, and one row per t.
FrameRecording RecordingFromFrameTable(const Eigen::VectorXd& t, const Eigen::MatrixXd& frames,
                                       const RigidPose& X_WS0);
// The rigid-body map (MAP.yaml text) of RecordingFromFrameTable's names.
std::string FrameTableRigidBodyMap(int num_segments);
// A twin's frame table written as a lab's OptiTrack Motive export, for softdob_frames with
// FrameTableRigidBodyMap's map: Y-up (Motive's default), the arm hanging from a base 1.5 m
// above the floor (S_0's z, down the arm, along world -y: X_WS0 = R_x(90 deg)), millimetres
// and 6 decimals as Motive writes them, marker columns included, the frame rate from t.
// Both twins (softdob_twin, softdob_mujoco_twin) write their mocap with it.
void WriteLabMotiveExport(const std::string& path, const Eigen::VectorXd& t,
                          const Eigen::MatrixXd& frames);

// |q| - 1 beyond this is an error, not noise: Motive writes 6 decimals, so a quaternion
// read back has |q| - 1 below 4 * 0.5e-6 = 2e-6; 1e-3 leaves margin for other writers
// (fewer decimals) while catching a swapped column or an Euler angle read as a component.
inline constexpr double kMaxQuaternionNormError = 1e-3;

// The plain frames format for a model with n segments: a numeric CSV (csv_table.h) with
// t [s] and, for k = 1..n, e{k}_x, e{k}_y, e{k}_z [m] and either e{k}_qx, e{k}_qy,
// e{k}_qz, e{k}_qw or e{k}_R11 .. e{k}_R33 (row-major), optionally the same for k = 0
// (the base; else the identity). Throws InputError on a Motive export given as frames
// (with a hint), csv_table.h's errors, a missing column (naming it), frames beyond e{n},
// a non-unit quaternion or a matrix that is not a rotation (|R^T R - I|_F > 1e-4 or
// det R < 0; line and column), time not strictly increasing.
FrameRecording ReadFramesCsv(const std::string& path, int num_segments);
FrameRecording ParseFramesCsv(const std::string& text, const std::string& name,
                              int num_segments);

struct GapFillStats {
  int read = 0;          // samples in the file
  int interpolated = 0;  // samples with at least one body interpolated (complete after it)
  int dropped = 0;       // samples still incomplete (to be dropped)
  double longest_gap = 0;  // [s] longest interval between measured poses of one body
};

// Fills each body's dropped frames by interpolation between its measured neighbours k0 <
// k1 when t[k1] - t[k0] <= max_interp [s] (positions linearly, orientations by slerp);
// longer gaps and gaps at the start or end stay missing. max_interp <= 0: no filling.
GapFillStats FillDroppedFrames(double max_interp, FrameRecording* recording);

// Fixed offsets X_BkSk of each body to its segment's frame (k = 1..n; entry 0, the base,
// is the identity), from a recording at a known posture.
struct FrameCalibration {
  std::vector<RigidPose> offsets;  // n + 1; empty: uncalibrated (all identity)
  Eigen::VectorXd q_rest;          // nq: the posture of the calibration recording
  int samples = 0;                 // complete samples averaged
  std::vector<double> position_spread;  // n + 1 [m]: rms of each body's relative position
  std::vector<double> rotation_spread;  // n + 1 [rad]: rms of its relative rotation angle
};

// Averages each body's pose relative to the base over the complete samples of `rest`
// (the chordal mean of quaternions and the mean position) and takes
//     X_BkSk = (X_B0Bk)^-1 X_S0Sk(q_rest)
// with X_S0Sk from the model's forward kinematics. Throws InputError (the recording's
// file) when it has no complete sample; CHECKs sizes (q_rest: nq; n + 1 bodies).
FrameCalibration CalibrateFrames(const Model& model, const FrameRecording& rest,
                                 const Eigen::VectorXd& q_rest);

// One sample's fit (the online call).
struct FrameFit {
  Eigen::VectorXd q;                    // nq [m]
  std::vector<double> residual;         // n: InvertFrames' cost (inverse_map.h), 0 if exact
  std::vector<double> position_error;   // n [m]: |t_fit - t_meas| of S_{k} in S_{k-1}
  std::vector<double> rotation_error;   // n [rad]: angle of R_fit^T R_meas
  std::vector<double> twist;            // n [rad]: twist about the backbone (z of S_k in
                                        // S_{k-1}, swing-twist split), which PCC cannot
                                        // represent, in (-pi, pi]
};

// bodies: n + 1 world poses X_WBk (any common world frame); calibration may be empty.
// CHECKs sizes. About 2 us per segment on noisy frames (InvertFrames with
// RefineSolver::kTiny; benchmarks/problems/mocap_benchmark.cc).
FrameFit FitFrameSet(const Model& model, const std::vector<RigidPose>& bodies,
                     const FrameCalibration& calibration = {});

// The segment frames S_0..S_n in S_0 of one sample (the first step of FitFrameSet).
void RelativeSegmentFrames(const std::vector<RigidPose>& bodies,
                           const FrameCalibration& calibration,
                           std::vector<Eigen::Matrix3d>* R, std::vector<Eigen::Vector3d>* o);

// Zero-order hold of a controller log onto the mocap times: for each t in `times`,
// the row of (t_u, u) with the largest t_u <= t + time_offset + kZeroOrderHoldClockTolerance
// (the command in force then; time_offset [s] is the controller clock minus the mocap
// clock). valid[i] = 0 when t + time_offset is more than the tolerance before the first or
// after the last controller sample (ZOH is not defined there). t_u must be strictly
// increasing (CHECK).
// The tolerance is Motive's time resolution (it writes Time (Seconds) with 6 decimals): a
// frame and a command of the same instant, stamped by two writers, differ by their
// rounding, and without it the frame would take the previous command, one whole sample
// late (the twins' 100 Hz logs did: 2 kPa at every step). 1 us is far below any sample
// period a lab uses.
inline constexpr double kZeroOrderHoldClockTolerance = 1e-6;
Eigen::MatrixXd ZeroOrderHold(const Eigen::VectorXd& t_u, const Eigen::MatrixXd& u,
                              const std::vector<double>& times, double time_offset,
                              std::vector<char>* valid);

// softdob_frames' whole job as one call (the CLI and the Python module's read_mocap): reads
// the recording (format "motive" with the rigid-body map, or "frames"), fills gaps up to
// max_interp [s], calibrates the body offsets on a rest recording (optional), holds the
// controller log's u onto the mocap times (optional) and fits q to every complete sample
// inside the controller log's span.
struct MocapImportSettings {
  std::string input;          // the recording (Motive CSV export or frames CSV)
  std::string format;         // "motive" or "frames"
  std::string rigid_bodies;   // format "motive": the rigid-body map (YAML)
  std::string inputs;         // the controller log (t, u0..) or ""
  double time_offset = 0.0;   // [s] controller clock minus mocap clock
  double max_interp = 0.0;    // [s] longest gap filled by interpolation; 0: none
  std::string calibrate;      // a rest recording of the same format, or ""
  Eigen::VectorXd calibration_q;  // the rest posture (nq) [m]; empty: zeros
};

struct MocapImport {
  FrameRecording recording;   // as read, gaps filled
  GapFillStats gaps;
  FrameRecording rest;        // the calibration recording (when calibrate is given)
  FrameCalibration calibration;
  std::vector<int> rows;      // recording samples written
  Eigen::MatrixXd log;        // rows x (1 + nq + nu): t, q, u (nu = 0 without inputs)
  Eigen::MatrixXd fit;        // rows x (1 + 4 n): t, position_error, rotation_error, twist, residual
  int nu = 0;                 // columns u of log
  int outside_inputs = 0;     // complete samples outside the controller log's span
  // The column names of log (t, q0.., u0..) and of fit (t, position_error1.., ...).
  std::vector<std::string> LogColumns(const Model& model) const;
  std::vector<std::string> FitColumns(const Model& model) const;
};

// Throws InputError naming the file and field (bad settings, files, no frame left).
MocapImport ImportMocap(const Model& model, const MocapImportSettings& settings);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_MOCAP_IMPORT_H_
