#include "problems/mocap_import.h"

#include <glog/logging.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/internal/mocap_text.h"
#include "problems/inverse_map.h"
#include "problems/kinematics.h"
#include "problems/pcc_segment.h"

namespace softdob {

RigidPose Compose(const RigidPose& X_AB, const RigidPose& X_BC) {
  return {X_AB.rotation * X_BC.rotation, X_AB.position + X_AB.rotation * X_BC.position};
}

RigidPose Inverse(const RigidPose& X_AB) {
  const Eigen::Quaterniond R_BA = X_AB.rotation.conjugate();
  return {R_BA, -(R_BA * X_AB.position)};
}

bool FrameRecording::Complete(int k) const {
  return std::none_of(missing[k].begin(), missing[k].end(), [](char m) { return m != 0; });
}

// ---------------------------------------------------------------- rigid-body map (YAML)

RigidBodyMap ParseRigidBodyMap(const std::string& yaml, const std::string& name,
                               int expected_segments) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw InputError(name, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  auto line_of = [](const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; };
  if (!root.IsMap()) throw InputError(name, 1, "", "expected 'base: NAME' and 'segments: [NAME, ...]'");
  auto scalar = [&](const YAML::Node& n, const std::string& field) {
    if (!n.IsDefined() || n.IsNull()) throw InputError(name, line_of(root), field, "required field is missing");
    if (!n.IsScalar() || n.Scalar().empty()) {
      throw InputError(name, line_of(n), field, "expected a rigid body's name (Motive's Name row)");
    }
    return n.Scalar();
  };
  RigidBodyMap map;
  map.base = scalar(root["base"], "base");
  const YAML::Node seg = root["segments"];
  if (!seg.IsDefined() || !seg.IsSequence() || seg.size() == 0) {
    throw InputError(name, seg.IsDefined() ? line_of(seg) : line_of(root), "segments",
                     "expected a list of rigid-body names, base to tip");
  }
  std::set<std::string> seen = {map.base};
  for (size_t i = 0; i < seg.size(); ++i) {
    const std::string field = "segments[" + std::to_string(i) + "]";
    map.segments.push_back(scalar(seg[i], field));
    if (!seen.insert(map.segments.back()).second) {
      throw InputError(name, line_of(seg[i]), field, "'" + map.segments.back() + "' is named twice");
    }
  }
  if (expected_segments >= 0 && static_cast<int>(map.segments.size()) != expected_segments) {
    throw InputError(name, line_of(seg), "segments",
                     "expected " + std::to_string(expected_segments) +
                         " names (one per segment of the model), got " +
                         std::to_string(map.segments.size()));
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    LOG_IF(WARNING, key != "base" && key != "segments")
        << name << ":" << line_of(kv.first) << ": " << key << ": unknown key ignored";
  }
  return map;
}

RigidBodyMap ReadRigidBodyMap(const std::string& path, int expected_segments) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open rigid-body map");
  std::stringstream s;
  s << in.rdbuf();
  return ParseRigidBodyMap(s.str(), path, expected_segments);
}

// ---------------------------------------------------------------- plain frames format

namespace {

// The first line that csv_table.h treats as the header (not blank, not '#').
int HeaderLine(const std::string& text) {
  const std::vector<std::string> lines = internal::SplitLines(text);
  for (size_t k = 0; k < lines.size(); ++k) {
    const auto b = lines[k].find_first_not_of(" \t");
    if (b != std::string::npos && lines[k][b] != '#') return static_cast<int>(k) + 1;
  }
  return 1;
}

// Frames beyond e{n}: a model / file mismatch, not extra columns to ignore.
void CheckFrameColumns(const CsvTable& table, int n, int header_line) {
  for (const auto& c : table.columns) {
    if (c.size() < 3 || c[0] != 'e' || !std::isdigit(static_cast<unsigned char>(c[1]))) continue;
    const int k = std::atoi(c.c_str() + 1);
    if (k > n) {
      throw InputError(table.path, header_line, c,
                       "frame e" + std::to_string(k) + " but the model has " + std::to_string(n) +
                           " segments (frames e1..e" + std::to_string(n) + ", optional e0)");
    }
  }
}

// Frame k's pose at every row; false when k = 0 and the file has no e0 columns.
bool ReadFrameColumns(const CsvTable& table, int k, int header_line, FrameRecording* r) {
  const std::string p = "e" + std::to_string(k) + "_";
  const bool any = std::any_of(table.columns.begin(), table.columns.end(),
                               [&](const std::string& c) { return c.rfind(p, 0) == 0; });
  if (k == 0 && !any) return false;
  auto col = [&](const std::string& name) {
    const int c = table.ColumnIndex(p + name);
    if (c < 0) throw InputError(table.path, header_line, p + name, "required column is missing from the header");
    return c;
  };
  const int cx = col("x"), cy = col("y"), cz = col("z");
  const bool quat = table.ColumnIndex(p + "R11") < 0;
  std::vector<int> rc;
  for (const char* s : {"qx", "qy", "qz", "qw"}) if (quat) rc.push_back(col(s));
  for (const char* s : {"R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33"}) {
    if (!quat) rc.push_back(col(s));
  }
  for (int i = 0; i < table.rows(); ++i) {
    const auto row = table.data.row(i);
    RigidPose& X = r->poses[i][k];
    X.position = Eigen::Vector3d(row[cx], row[cy], row[cz]);
    if (quat) {
      X.rotation = internal::CheckedQuaternion(row[rc[0]], row[rc[1]], row[rc[2]], row[rc[3]],
                                               table.path, table.lines[i], p + "qx.." + p + "qw");
      continue;
    }
    Eigen::Matrix3d R;
    for (int e = 0; e < 9; ++e) R(e / 3, e % 3) = row[rc[e]];
    // 6-decimal cells perturb R^T R - I by ~3e-6 per entry (~1e-5 in norm); 1e-4 keeps a
    // margin while refusing a scaled, sheared or reflected matrix.
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0) {
      std::ostringstream m;
      m << "not a rotation matrix (|R^T R - I| = " << (R.transpose() * R - Eigen::Matrix3d::Identity()).norm()
        << ", det " << R.determinant() << "; expected row-major R11..R33 of a rotation)";
      throw InputError(table.path, table.lines[i], p + "R11.." + p + "R33", m.str());
    }
    X.rotation = Eigen::Quaterniond(R).normalized();
  }
  return true;
}

}  // namespace

FrameRecording ParseFramesCsv(const std::string& text, const std::string& name,
                              int num_segments) {
  CHECK_GE(num_segments, 1);
  if (text.rfind("Format Version", 0) == 0) {
    throw InputError(name, 1, "column 1", "an OptiTrack Motive export, not a frames CSV: use --format=motive");
  }
  const CsvTable table = ParseCsv(text, name, 1);
  const int header_line = HeaderLine(text);
  CheckFrameColumns(table, num_segments, header_line);
  FrameRecording r;
  r.path = name;
  r.format = "frames";
  const Eigen::VectorXd t = table.Column("t");
  r.t.assign(t.data(), t.data() + t.size());
  r.lines = table.lines;
  r.poses.assign(table.rows(), std::vector<RigidPose>(num_segments + 1));
  r.missing.assign(table.rows(), std::vector<char>(num_segments + 1, 0));
  r.interpolated.assign(table.rows(), 0);
  for (int k = 0; k <= num_segments; ++k) {
    r.body_names.push_back("e" + std::to_string(k));
    ReadFrameColumns(table, k, header_line, &r);  // e0 absent: the identity (S_0 itself)
  }
  internal::CheckIncreasingTime(r, "t");
  return r;
}

FrameRecording ReadFramesCsv(const std::string& path, int num_segments) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::stringstream s;
  s << in.rdbuf();
  return ParseFramesCsv(s.str(), path, num_segments);
}

// ---------------------------------------------------------------- dropped frames

GapFillStats FillDroppedFrames(double max_interp, FrameRecording* r) {
  GapFillStats stats;
  stats.read = r->samples();
  for (int b = 0; b < r->bodies(); ++b) {
    int last = -1;  // last sample where body b was measured
    for (int k = 0; k < r->samples(); ++k) {
      if (r->missing[k][b]) continue;
      if (last >= 0 && k > last + 1) {
        const double gap = r->t[k] - r->t[last];
        stats.longest_gap = std::max(stats.longest_gap, gap);
        if (gap <= max_interp) {
          const RigidPose& A = r->poses[last][b];
          const RigidPose& B = r->poses[k][b];
          for (int j = last + 1; j < k; ++j) {
            // s in (0, 1) by time; positions linear, orientations on the shorter arc.
            const double s = (r->t[j] - r->t[last]) / gap;
            r->poses[j][b] = {A.rotation.slerp(s, B.rotation), (1 - s) * A.position + s * B.position};
            r->missing[j][b] = 0;
            r->interpolated[j] = 1;
          }
        }
      }
      last = k;
    }
  }
  for (int k = 0; k < r->samples(); ++k) {
    if (!r->Complete(k)) ++stats.dropped;
    else if (r->interpolated[k]) ++stats.interpolated;
  }
  return stats;
}

// ---------------------------------------------------------------- calibration and fit

void RelativeSegmentFrames(const std::vector<RigidPose>& bodies,
                           const FrameCalibration& calibration,
                           std::vector<Eigen::Matrix3d>* R, std::vector<Eigen::Vector3d>* o) {
  const size_t n1 = bodies.size();
  CHECK(calibration.offsets.empty() || calibration.offsets.size() == n1)
      << "calibration offsets: expected " << n1 << ", got " << calibration.offsets.size();
  R->resize(n1);
  o->resize(n1);
  const RigidPose X_B0W = Inverse(bodies[0]);
  for (size_t k = 0; k < n1; ++k) {
    // X_S0Sk = X_B0W X_WBk X_BkSk (X_B0S0 = identity: the base body defines S_0).
    RigidPose X = k == 0 ? RigidPose{} : Compose(X_B0W, bodies[k]);
    if (k > 0 && !calibration.offsets.empty()) X = Compose(X, calibration.offsets[k]);
    (*R)[k] = X.rotation.toRotationMatrix();
    (*o)[k] = X.position;
  }
}

FrameCalibration CalibrateFrames(const Model& model, const FrameRecording& rest,
                                 const Eigen::VectorXd& q_rest) {
  const int n = model.num_segments();
  CHECK_EQ(rest.bodies(), n + 1) << "bodies: expected " << n + 1 << ", got " << rest.bodies();
  CHECK_EQ(q_rest.size(), model.nq()) << "q_rest: expected " << model.nq() << ", got " << q_rest.size();
  FrameCalibration cal;
  cal.q_rest = q_rest;
  std::vector<Eigen::Vector4d> qsum(n + 1, Eigen::Vector4d::Zero());
  std::vector<Eigen::Vector3d> psum(n + 1, Eigen::Vector3d::Zero());
  std::vector<std::vector<RigidPose>> rel;
  for (int k = 0; k < rest.samples(); ++k) {
    if (!rest.Complete(k)) continue;
    rel.emplace_back(n + 1);
    for (int b = 1; b <= n; ++b) {
      RigidPose X = Compose(Inverse(rest.poses[k][0]), rest.poses[k][b]);
      // Chordal mean: quaternions on the hemisphere of the first sample's, summed.
      if (rel.size() > 1 && X.rotation.coeffs().dot(rel[0][b].rotation.coeffs()) < 0) {
        X.rotation.coeffs() *= -1;
      }
      rel.back()[b] = X;
      qsum[b] += X.rotation.coeffs();
      psum[b] += X.position;
    }
  }
  cal.samples = static_cast<int>(rel.size());
  if (cal.samples == 0) {
    throw InputError(rest.path, 0, "--calibrate", "no sample with every rigid body tracked");
  }
  Kinematics kin;
  CalcKinematics(model, q_rest, &kin);
  cal.offsets.assign(n + 1, RigidPose{});
  cal.position_spread.assign(n + 1, 0.0);
  cal.rotation_spread.assign(n + 1, 0.0);
  for (int b = 1; b <= n; ++b) {
    RigidPose mean{Eigen::Quaterniond(Eigen::Vector4d(qsum[b].normalized())), psum[b] / cal.samples};
    for (const auto& s : rel) {
      cal.position_spread[b] += (s[b].position - mean.position).squaredNorm() / cal.samples;
      cal.rotation_spread[b] += std::pow(s[b].rotation.angularDistance(mean.rotation), 2) / cal.samples;
    }
    cal.position_spread[b] = std::sqrt(cal.position_spread[b]);
    cal.rotation_spread[b] = std::sqrt(cal.rotation_spread[b]);
    // X_BkSk = (X_B0Bk)^-1 X_S0Sk(q_rest).
    const RigidPose X_S0Sk{Eigen::Quaterniond(kin.R[b]), kin.o[b]};
    cal.offsets[b] = Compose(Inverse(mean), X_S0Sk);
  }
  return cal;
}

FrameFit FitFrameSet(const Model& model, const std::vector<RigidPose>& bodies,
                     const FrameCalibration& calibration) {
  const int n = model.num_segments();
  CHECK_EQ(static_cast<int>(bodies.size()), n + 1)
      << "bodies: expected " << n + 1 << ", got " << bodies.size();
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> o;
  RelativeSegmentFrames(bodies, calibration, &R, &o);
  FrameFit fit;
  fit.q = InvertFrames(model, R, o, &fit.residual, /*refine=*/true, RefineSolver::kTiny);
  fit.position_error.resize(n);
  fit.rotation_error.resize(n);
  fit.twist.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d R_rel = R[i].transpose() * R[i + 1];
    const Eigen::Vector3d t_rel = R[i].transpose() * (o[i + 1] - o[i]);
    const Segment& seg = model.segments[i];
    const int a = model.offset(i);
    const double length = seg.rest_length + (seg.elongation ? fit.q[a + 2] : 0.0);
    SegmentPose<double> pose;
    CalcSegmentPose<double>(fit.q[a], fit.q[a + 1], length, seg.radius, 1.0, false, &pose);
    fit.position_error[i] = (pose.t - t_rel).norm();
    fit.rotation_error[i] = Eigen::AngleAxisd(pose.R.transpose() * R_rel).angle();
    // Swing-twist split about z: q = q_swing q_twist with q_swing's z = 0 (a PCC bend is a
    // rotation about an axis in the xy plane), so the twist angle is 2 atan2(q_z, q_w).
    Eigen::Quaterniond qr(R_rel);
    if (qr.w() < 0) qr.coeffs() *= -1;
    fit.twist[i] = 2.0 * std::atan2(qr.z(), qr.w());
  }
  return fit;
}

// ---------------------------------------------------------------- twins' frames

FrameRecording RecordingFromFrameTable(const Eigen::VectorXd& t, const Eigen::MatrixXd& frames,
                                       const RigidPose& X_WS0) {
  CHECK_EQ(frames.rows(), t.size()) << "frames: expected " << t.size() << " rows, got " << frames.rows();
  CHECK(frames.cols() >= 7 && frames.cols() % 7 == 0) << "frames: expected 7 n columns, got " << frames.cols();
  const int n = static_cast<int>(frames.cols() / 7);
  FrameRecording r;
  r.path = "frame table";
  r.format = "motive";
  r.body_names.push_back("base");
  for (int k = 1; k <= n; ++k) r.body_names.push_back("segment" + std::to_string(k));
  r.t.assign(t.data(), t.data() + t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    std::vector<RigidPose> poses(n + 1, X_WS0);
    for (int k = 1; k <= n; ++k) {
      const auto f = frames.row(i).segment<7>(7 * (k - 1));
      const RigidPose X_S0Ek{Eigen::Quaterniond(f[6], f[3], f[4], f[5]).normalized(), f.head<3>().transpose()};
      poses[k] = Compose(X_WS0, X_S0Ek);
    }
    r.poses.push_back(poses);
    r.lines.push_back(static_cast<int>(i) + 2);
  }
  r.missing.assign(t.size(), std::vector<char>(n + 1, 0));
  r.interpolated.assign(t.size(), 0);
  return r;
}

std::string FrameTableRigidBodyMap(int num_segments) {
  std::string s = "# Motive rigid bodies of the twin's export (mocap_import.h)\nbase: base\nsegments: [";
  for (int k = 1; k <= num_segments; ++k) s += (k > 1 ? ", segment" : "segment") + std::to_string(k);
  return s + "]\n";
}

void WriteLabMotiveExport(const std::string& path, const Eigen::VectorXd& t,
                          const Eigen::MatrixXd& frames) {
  RigidPose X_WS0;
  X_WS0.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  X_WS0.position = Eigen::Vector3d(0.0, 1.5, 0.0);
  MotiveExportOptions o;
  o.length_units = "Millimeters";
  if (t.size() > 1) o.frame_rate = std::round((t.size() - 1) / (t[t.size() - 1] - t[0]));
  WriteMotiveCsv(path, RecordingFromFrameTable(t, frames, X_WS0), o);
}

// ---------------------------------------------------------------- controller log

Eigen::MatrixXd ZeroOrderHold(const Eigen::VectorXd& t_u, const Eigen::MatrixXd& u,
                              const std::vector<double>& times, double time_offset,
                              std::vector<char>* valid) {
  CHECK_EQ(t_u.size(), u.rows()) << "ZeroOrderHold: expected " << t_u.size() << " rows of u, got " << u.rows();
  CHECK_GE(t_u.size(), 1);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(times.size()), u.cols());
  valid->assign(times.size(), 0);
  const double* begin = t_u.data();
  const double* end = t_u.data() + t_u.size();
  for (size_t i = 0; i < times.size(); ++i) {
    // A command stamped up to kZeroOrderHoldClockTolerance after the frame counts as in
    // force: two clocks' stamps of one instant differ by their text's rounding.
    const double s = times[i] + time_offset + kZeroOrderHoldClockTolerance;
    if (s < t_u[0] || s - 2 * kZeroOrderHoldClockTolerance > t_u[t_u.size() - 1]) continue;
    // The last controller sample at or before s: the command in force at s.
    const Eigen::Index k = (std::upper_bound(begin, end, s) - begin) - 1;
    out.row(static_cast<Eigen::Index>(i)) = u.row(k);
    (*valid)[i] = 1;
  }
  return out;
}

namespace {

FrameRecording ReadRecording(const std::string& path, const Model& model, const MocapImportSettings& s) {
  if (s.format == "frames") return ReadFramesCsv(path, model.num_segments());
  return ReadMotiveCsv(path, ReadRigidBodyMap(s.rigid_bodies, model.num_segments()));
}

// The controller's u on the mocap times (rows x nu; valid[k] = 0 outside its span).
Eigen::MatrixXd ReadControllerInputs(const Model& model, const MocapImportSettings& s,
                                     const FrameRecording& rec, std::vector<char>* valid) {
  const CsvTable table = ReadCsv(s.inputs, 1);
  CheckStrictlyIncreasing(table, "t");
  const int nu = table.CountColumns("u");
  if (nu != model.nu()) {
    throw InputError(s.inputs, 1, "u0..",
                     "expected " + std::to_string(model.nu()) + " columns u0..u" +
                         std::to_string(model.nu() - 1) + " (the inputs of model " + model.name +
                         "), got " + std::to_string(nu));
  }
  return ZeroOrderHold(table.Column("t"), table.Columns("u"), rec.t, s.time_offset, valid);
}

void CheckImportSettings(const Model& model, const MocapImportSettings& s) {
  if (s.input.empty()) throw InputError("", 0, "--input", "required (--input=...)");
  if (s.format != "motive" && s.format != "frames") {
    throw InputError("", 0, "--format", "expected motive or frames, got '" + s.format + "'");
  }
  if (s.format == "motive" && s.rigid_bodies.empty()) {
    throw InputError("", 0, "--rigid_bodies", "--format=motive needs the rigid-body map (MAP.yaml)");
  }
  if (!(s.max_interp >= 0) || !std::isfinite(s.max_interp)) {
    throw InputError("", 0, "--max_interp", "must be a finite number of seconds >= 0");
  }
  if (!std::isfinite(s.time_offset)) throw InputError("", 0, "--time_offset", "must be finite");
  if (s.calibration_q.size() != 0 && s.calibration_q.size() != model.nq()) {
    throw InputError("", 0, "--calibration_q", "expected " + std::to_string(model.nq()) + " values, got " +
                                                   std::to_string(s.calibration_q.size()));
  }
}

// q for every complete sample inside the inputs' span.
void FitAllFrames(const Model& model, const Eigen::MatrixXd& u, const std::vector<char>& u_valid,
                  MocapImport* f) {
  const FrameRecording& rec = f->recording;
  const int n = model.num_segments(), nq = model.nq(), nu = static_cast<int>(u.cols());
  for (int k = 0; k < rec.samples(); ++k) {
    if (!rec.Complete(k)) continue;
    if (!u_valid.empty() && !u_valid[k]) {
      ++f->outside_inputs;
      continue;
    }
    f->rows.push_back(k);
  }
  const int rows = static_cast<int>(f->rows.size());
  f->nu = nu;
  f->log.resize(rows, 1 + nq + nu);
  f->fit.resize(rows, 1 + 4 * n);
  for (int r = 0; r < rows; ++r) {
    const int k = f->rows[r];
    const FrameFit fit = FitFrameSet(model, rec.poses[k], f->calibration);
    f->log(r, 0) = f->fit(r, 0) = rec.t[k];
    f->log.row(r).segment(1, nq) = fit.q.transpose();
    if (nu > 0) f->log.row(r).tail(nu) = u.row(k);
    for (int i = 0; i < n; ++i) {
      f->fit(r, 1 + i) = fit.position_error[i];
      f->fit(r, 1 + n + i) = fit.rotation_error[i];
      f->fit(r, 1 + 2 * n + i) = fit.twist[i];
      f->fit(r, 1 + 3 * n + i) = fit.residual[i];
    }
  }
}

// (appending instead of "q" + to_string: GCC 12's -Wrestrict false positive)
std::string Numbered(std::string prefix, int i) { return prefix.append(std::to_string(i)); }

}  // namespace

std::vector<std::string> MocapImport::LogColumns(const Model& model) const {
  std::vector<std::string> cols = {"t"};
  for (int a = 0; a < model.nq(); ++a) cols.push_back(Numbered("q", a));
  for (int a = 0; a < nu; ++a) cols.push_back(Numbered("u", a));
  return cols;
}

std::vector<std::string> MocapImport::FitColumns(const Model& model) const {
  std::vector<std::string> cols = {"t"};
  for (const char* name : {"position_error", "rotation_error", "twist", "residual"}) {
    for (int i = 1; i <= model.num_segments(); ++i) cols.push_back(Numbered(name, i));
  }
  return cols;
}

MocapImport ImportMocap(const Model& model, const MocapImportSettings& s) {
  CheckImportSettings(model, s);
  MocapImport f;
  f.recording = ReadRecording(s.input, model, s);
  f.gaps = FillDroppedFrames(s.max_interp, &f.recording);
  if (!s.calibrate.empty()) {
    f.rest = ReadRecording(s.calibrate, model, s);
    const Eigen::VectorXd q_rest =
        s.calibration_q.size() == 0 ? Eigen::VectorXd::Zero(model.nq()) : s.calibration_q;
    f.calibration = CalibrateFrames(model, f.rest, q_rest);
  }
  std::vector<char> u_valid;
  const Eigen::MatrixXd u = s.inputs.empty() ? Eigen::MatrixXd(f.recording.samples(), 0)
                                             : ReadControllerInputs(model, s, f.recording, &u_valid);
  FitAllFrames(model, u, u_valid, &f);
  if (f.rows.empty()) {
    throw InputError(s.input, 0, "", "no frame left: " + std::to_string(f.gaps.dropped) +
                                         " incomplete, " + std::to_string(f.outside_inputs) +
                                         " outside the --inputs log's time span");
  }
  return f;
}

}  // namespace softdob
