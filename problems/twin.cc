#include "problems/twin.h"

#include <glog/logging.h>

#include <algorithm>
#include <random>

#include "problems/dynamics.h"
#include "problems/inverse_map.h"
#include "problems/kinematics.h"

namespace softdob {

TwinOptions TwinOptions::Nominal() {
  TwinOptions o;
  o.subsegments = 1;
  o.stiffness_variation = 0;
  o.stiffening = 0;
  o.gain_spread = 0;
  o.mocap_position_noise = 0;
  o.mocap_rotation_noise = 0;
  return o;
}

int Twin::truth_frame_of(int physical_segment) const {
  return physical_segment * options.subsegments;
}

Model MakePaperArmModel() {
  Model m;
  m.name = "paper_arm";
  for (int i = 0; i < 3; ++i) m.segments.push_back({0.109, 0.02, 0.135, true});
  // 4.241 N/mm on every coordinate; damping [.48 ... .49] N s/mm.
  m.stiffness = 4241.0 * Eigen::MatrixXd::Identity(9, 9);
  Eigen::VectorXd d(9);
  d << 480, 650, 480, 500, 840, 570, 340, 640, 490;
  m.damping = d.asDiagonal();
  m.gravity = Eigen::Vector3d(0, 0, 9.81);
  m.input_model = InputModel::kChambers;
  m.chamber_moment_slope = 1.80682e-6;  // 180.682 N mm / bar = 0.180682 N m / 1e5 Pa
  m.chamber_gain.assign(12, 1.0);
  ChooseQuadrature(&m);
  return m;
}

Twin MakeTwin(const TwinOptions& o) {
  CHECK_GE(o.subsegments, 1);
  CHECK_GE(o.stiffness_variation, 0.0);
  CHECK_LT(o.stiffness_variation, 1.0);
  Twin twin;
  twin.options = o;
  twin.nominal = MakePaperArmModel();
  const Model& nom = twin.nominal;
  const int N = o.subsegments;
  // Relative stiffness of sub-segment j, normalised so the series compliance is nominal:
  // sum_j 1 / (N w_j) = 1.
  std::vector<double> w(N, 1.0);
  for (int j = 0; j < N; ++j) {
    w[j] = N == 1 ? 1.0 : 1.0 + o.stiffness_variation * (0.5 - static_cast<double>(j) / (N - 1));
  }
  double compliance = 0;
  for (double x : w) compliance += 1.0 / (N * x);
  for (double& x : w) x *= compliance;
  Model& tr = twin.truth;
  tr.name = "paper_arm_truth";
  const int nq = 9 * N;
  tr.stiffness = Eigen::MatrixXd::Zero(nq, nq);
  tr.damping = Eigen::MatrixXd::Zero(nq, nq);
  for (int i = 0; i < 3; ++i) {
    const Segment& s = nom.segments[i];
    for (int j = 0; j < N; ++j) {
      tr.segments.push_back({s.rest_length / N, s.radius, s.mass / N, true, o.stiffening});
      const int a = 3 * (i * N + j);
      for (int k = 0; k < 3; ++k) {
        // In series: N sub-segments of stiffness N w_j k add up to the nominal k.
        tr.stiffness(a + k, a + k) = N * w[j] * nom.stiffness(3 * i + k, 3 * i + k);
        tr.damping(a + k, a + k) = N * w[j] * nom.damping(3 * i + k, 3 * i + k);
      }
    }
  }
  tr.gravity = nom.gravity;
  tr.input_model = InputModel::kChambers;
  tr.chamber_moment_slope = nom.chamber_moment_slope;
  // Chamber k of physical segment i has one gain, shared by its sub-segments.
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal;
  std::vector<double> gain(12);
  for (double& g : gain) g = 1.0 + o.gain_spread * std::clamp(normal(rng), -3.0, 3.0);
  tr.chamber_gain.resize(4 * 3 * N);
  twin.input_map = Eigen::MatrixXd::Zero(4 * 3 * N, 12);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < N; ++j) {
      for (int k = 0; k < 4; ++k) {
        const int col = 4 * (i * N + j) + k;
        tr.chamber_gain[col] = gain[4 * i + k];
        twin.input_map(col, 4 * i + k) = 1.0;
      }
    }
  }
  ChooseQuadrature(&tr);
  const std::string err = ValidateModel(tr);
  CHECK(err.empty()) << err;
  return twin;
}

TwinLog SimulateTwin(const Twin& twin, const TwinRun& run) {
  CHECK(run.pressures) << "TwinRun " << run.name << ": pressures(t) is required";
  Scenario sc;
  sc.name = run.name;
  sc.model = twin.truth;
  const Eigen::MatrixXd map = twin.input_map;
  const Signal pressures = run.pressures;
  sc.input = [map, pressures](double t) -> Eigen::VectorXd { return map * pressures(t); };
  sc.contacts = run.contacts;
  sc.point_loads = run.point_loads;
  sc.breakpoints = run.breakpoints;
  sc.options = run.options;
  sc.options.q_noise_std = 0;
  TwinLog log;
  log.truth = Simulate(sc);
  log.ok = log.truth.ok;
  log.error = log.truth.error;
  const int samples = static_cast<int>(log.truth.t.size());
  log.t = log.truth.t;
  log.q.resize(samples, 9);
  log.q_clean.resize(samples, 9);
  log.frames.resize(samples, 21);
  log.u.resize(samples, 12);
  log.f_ext = log.truth.f_ext;
  log.p_ext = log.truth.p_ext;
  std::mt19937_64 rng(run.mocap_seed);
  std::normal_distribution<double> normal;
  const TwinOptions& o = twin.options;
  Kinematics kin;
  std::vector<Eigen::Matrix3d> R(4), Rn(4);
  std::vector<Eigen::Vector3d> p(4), pn(4);
  for (int k = 0; k < samples; ++k) {
    CalcKinematics(twin.truth, Eigen::VectorXd(log.truth.q_true.row(k).transpose()), &kin);
    for (int i = 0; i <= 3; ++i) {
      const int f = twin.truth_frame_of(i);
      R[i] = kin.R[f];
      p[i] = kin.o[f];
      Rn[i] = R[i];
      pn[i] = p[i];
      if (i == 0) continue;  // the base frame is fixed and known
      const Eigen::Vector3d dp(normal(rng), normal(rng), normal(rng));
      const Eigen::Vector3d dw(normal(rng), normal(rng), normal(rng));
      pn[i] += o.mocap_position_noise * dp;
      const Eigen::Vector3d w = o.mocap_rotation_noise * dw;
      if (w.norm() > 0) Rn[i] = R[i] * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
      const Eigen::Quaterniond qn(Rn[i]);
      log.frames.row(k).segment<7>(7 * (i - 1)) << pn[i].transpose(), qn.x(), qn.y(), qn.z(), qn.w();
    }
    log.q.row(k) = InvertFrames(twin.nominal, Rn, pn).transpose();
    log.q_clean.row(k) = InvertFrames(twin.nominal, R, p).transpose();
    log.u.row(k) = run.pressures(log.t[k]).transpose();
  }
  return log;
}

std::vector<std::string> TwinLogColumns() {
  std::vector<std::string> c{"t"};
  for (int i = 0; i < 9; ++i) c.push_back("q" + std::to_string(i));
  for (int i = 0; i < 12; ++i) c.push_back("u" + std::to_string(i));
  for (int i = 0; i < 3; ++i) c.push_back("f_ext" + std::to_string(i));
  for (int i = 0; i < 3; ++i) c.push_back("p_ext" + std::to_string(i));
  for (int i = 0; i < 9; ++i) c.push_back("q_clean" + std::to_string(i));
  return c;
}

Eigen::MatrixXd TwinLogTable(const TwinLog& log) {
  Eigen::MatrixXd table(log.t.size(), 1 + 9 + 12 + 3 + 3 + 9);
  table << log.t, log.q, log.u, log.f_ext, log.p_ext, log.q_clean;
  return table;
}

}  // namespace softdob
