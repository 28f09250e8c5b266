// The MuJoCo twin (problems/mujoco_twin.h): the beam formula it is built on, the chamber
// map against the PCC model's statics, the energy balance, the push probe's contact force
// against the statics it must produce, ground-truth bookkeeping, determinism, bad input.
#include "problems/mujoco_twin.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "problems/errors.h"
#include "problems/inverse_map.h"
#include "problems/kinematics.h"
#include "problems/model_io.h"
#include "problems/statics.h"

namespace softdob {
namespace {

std::string ModelPath(const std::string& name) {
  return std::string(SOFTDOB_SOURCE_DIR) + "/data/models/" + name + ".yaml";
}

Model LoadArm(const std::string& name, bool gravity) {
  Model m = ReadModelFile(ModelPath(name));
  if (!gravity) m.gravity.setZero();
  return m;
}

MujocoTruthOptions Exact(int links) {
  MujocoTruthOptions o;
  o.links_per_segment = links;
  o.mocap_position_noise = 0.0;
  o.mocap_rotation_noise = 0.0;
  return o;
}

// Rotation angle of frame S_1 relative to S_0 = I (the settled chain's first segment end).
double BendAngle(const MujocoTwin& twin, const Eigen::VectorXd& u, double settle,
                 Eigen::VectorXd* q) {
  const MujocoTwin::Rest rest = twin.SettleAt(u, settle);
  // The inverse map's closed form (no least squares, which would trade the angle against
  // the position when the chain is not an arc): theta = |(dx, dy)| / d.
  *q = InvertFrames(twin.nominal(), rest.frame_rotations, rest.frame_origins, nullptr, false);
  const double d = twin.nominal().segments[0].radius;
  return std::hypot((*q)[0], (*q)[1]) / d;
}

// A constant internal moment M on a segment of a weightless chain bends it by M L / EI:
// the PCC arc of the beam formula, curvature M / EI (docs/twins.md), whatever the link
// count, and with a stiffness gradient too (the series compliance is kept). 1 %: the bound
// the issue sets; the chain's total angle is exact up to the settling residual.
TEST(MujocoTwin, ConstantMomentGivesTheBeamFormulasArc) {
  // Two segments of the soft arm, 40 links each (MuJoCo nests at most 90 links).
  Model m = LoadArm("soft_arm", /*gravity=*/false);
  m.segments.resize(2);
  m.stiffness = m.stiffness.topLeftCorner(4, 4).eval();
  m.damping = m.damping.topLeftCorner(4, 4).eval();
  const double L = m.segments[0].rest_length, d = m.segments[0].radius;
  const double EI = m.stiffness(0, 0) * d * d * L;
  const double M = 0.02;  // [N m] about the local x axis of segment 1 (u_0)
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  u[0] = M;
  for (double gradient : {0.0, 0.5}) {
    MujocoTruthOptions o = Exact(40);
    o.stiffness_gradient = gradient;
    const MujocoTwin twin(m, o);
    Eigen::VectorXd q;
    const double theta = BendAngle(twin, u, 8.0, &q);  // first mode decays e^-12
    EXPECT_NEAR(theta / L, M / EI, 0.01 * M / EI) << "gradient " << gradient;
    // About x: (dx, dy) = (0, d theta) (pcc_segment.h), and the other segments stay straight.
    EXPECT_NEAR(q[1], d * theta, 1e-9);
    EXPECT_LT(std::abs(q[0]), 1e-6 * std::abs(q[1]));
    EXPECT_LT(q.tail(2).norm(), 1e-3 * std::abs(q[1]));
  }
}

// The chamber pressures of the paper's arm, applied as hinge moments and slide forces,
// give the nominal PCC model's static equilibrium (weightless, no gradient, exact gains):
// checks the chamber map's signs, its moment/force split and the elongation stiffness.
// Tolerance 2 %: the chain of 20 links is a polygon, not an arc (O(1/N^2)), and its
// moments follow the local frame while A(q) is the PCC model's.
TEST(MujocoTwin, ChamberPressuresGiveThePccStatics) {
  const Model m = LoadArm("paper_arm", /*gravity=*/false);
  const MujocoTwin twin(m, Exact(20));
  for (int chamber : {0, 1}) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
    for (int seg = 0; seg < 3; ++seg) u[4 * seg + chamber] = 5e4;
    const Eigen::VectorXd q = twin.SettleAt(u, 3.0).q;
    const StaticSolution pcc = SolveStaticEquilibrium(m, u);
    ASSERT_TRUE(pcc.converged);
    EXPECT_LT((q - pcc.q).norm(), 0.02 * pcc.q.norm())
        << "chamber " << chamber + 1 << "\nmujoco " << q.transpose() << "\npcc    "
        << pcc.q.transpose();
  }
}

MujocoRun StepRun(const Model& m, double duration) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  u[0] = 0.03;
  u[3] = -0.02;
  MujocoRun run;
  run.name = "step";
  run.duration = duration;
  run.inputs = StepSignal(0.5, Eigen::VectorXd::Zero(m.nu()), u);
  return run;
}

// E(t) - E(0) = W_in - W_dissipated on a contact-free run of the sagging soft arm.
// MuJoCo's Euler step is first order, so the balance's error must fall about in half
// with the step (measured 1.08e-2 -> 5.6e-3); it must also be small in absolute terms.
TEST(MujocoTwin, EnergyBalanceConvergesWithTheTimestep) {
  const Model m = LoadArm("soft_arm", /*gravity=*/true);
  double previous = 0.0;
  for (double h : {0.005, 0.0025}) {
    MujocoTruthOptions o = Exact(10);
    o.timestep = h;
    const MujocoTwin twin(m, o);
    const MujocoLog log = twin.Simulate(StepRun(m, 4.0));
    ASSERT_TRUE(log.ok) << log.error;
    EXPECT_LT(log.energy_error, 0.03) << "h " << h;
    if (previous > 0) {
      EXPECT_LT(log.energy_error, 0.65 * previous);
    }
    previous = log.energy_error;
    EXPECT_TRUE(log.contacts.empty());
    EXPECT_EQ(log.f_ext.norm(), 0.0);
  }
}

// The force-controlled probe: its truth force reaches the target along the push
// direction at the pushed point, and the arm then sits where the PCC statics with
// tau_ext = Jv^T f put it (weightless paper arm, exact gains; 5 %: the chain is not an
// arc and the contact patch is a sphere on a cylinder, not a point).
TEST(MujocoTwin, PushProbeForceMatchesTargetAndStatics) {
  const Model m = LoadArm("paper_arm", /*gravity=*/false);
  const MujocoTwin twin(m, Exact(20));
  MujocoRun run;
  run.name = "push";
  run.duration = 4.0;
  run.inputs = [&](double) { return Eigen::VectorXd::Zero(m.nu()).eval(); };
  PointPush push;
  push.segment = 1;
  push.s = 0.5;
  push.direction = Eigen::Vector3d(1, 1, 0).normalized();
  push.force = 0.5;
  push.t_start = 0.5;
  push.t_end = 3.9;
  run.pushes = {push};
  const MujocoLog log = twin.Simulate(run);
  ASSERT_TRUE(log.ok) << log.error;
  // Held at the target over the last second of the hold (every sample: 0.01 N, the
  // controller's settled error is ~2e-3 N), parked (no force) after t_end.
  const Eigen::Index k_hold = static_cast<Eigen::Index>(3.5 / 0.01);
  for (Eigen::Index k = k_hold - 100; k <= k_hold; ++k) {
    EXPECT_NEAR(log.f_ext.row(k).norm(), 0.5, 0.01) << "t = " << log.t[k];
  }
  const Eigen::Vector3d f = log.f_ext.row(k_hold).transpose();
  EXPECT_GT(f.normalized().dot(push.direction), 0.999);
  EXPECT_EQ(log.f_ext.row(log.t.size() - 1).norm(), 0.0);
  ASSERT_EQ(log.contacts.size(), 1u);
  const MujocoContact& c = log.contacts[0];
  EXPECT_EQ(c.kind, "push");
  EXPECT_EQ(c.segment, 2);
  EXPECT_NEAR(c.s, 0.5, 0.05);
  EXPECT_GT(c.t_on, push.t_start);
  EXPECT_LT(c.t_on, push.t_start + 0.3);
  EXPECT_GT(c.t_off, push.t_end - 0.3);
  EXPECT_LE(c.t_off, push.t_end + 0.01);
  // The statics with that force at that point.
  const Eigen::VectorXd q_mj = log.q_clean.row(k_hold).transpose();
  Kinematics kin;
  CalcKinematics(m, q_mj, &kin);
  Eigen::Matrix3Xd Jv;
  CalcBodyPoint(m, q_mj, kin, 1, c.s, &Jv);
  const StaticSolution pcc =
      SolveStaticEquilibrium(m, Eigen::VectorXd::Zero(m.nu()), Jv.transpose() * f, q_mj);
  ASSERT_TRUE(pcc.converged);
  EXPECT_LT((q_mj - pcc.q).norm(), 0.05 * pcc.q.norm())
      << "mujoco " << q_mj.transpose() << "\npcc    " << pcc.q.transpose();
}

// Same seed, same log; another motion-capture seed, other noise; noise of the set size.
TEST(MujocoTwin, MotionCaptureIsSeededAndScaled) {
  const Model m = LoadArm("soft_arm", /*gravity=*/true);
  MujocoTruthOptions o = Exact(10);
  o.mocap_position_noise = 2e-4;
  o.mocap_rotation_noise = 0.0035;
  const MujocoTwin twin(m, o);
  MujocoRun run = StepRun(m, 2.0);
  const MujocoLog a = twin.Simulate(run);
  const MujocoLog b = twin.Simulate(run);
  run.mocap_seed = 2;
  const MujocoLog c = twin.Simulate(run);
  EXPECT_EQ((a.q - b.q).norm(), 0.0);
  EXPECT_GT((a.q - c.q).norm(), 0.0);
  EXPECT_EQ((a.q_clean - c.q_clean).norm(), 0.0);
  // The frame positions' noise: per-axis standard deviation 2e-4 m (201 samples x 9).
  const Eigen::MatrixXd diff = a.frames - c.frames;
  double ss = 0.0;
  int count = 0;
  for (int k = 0; k < diff.rows(); ++k) {
    for (int e = 0; e < 3; ++e) {
      ss += diff.row(k).segment<3>(7 * e).squaredNorm();
      count += 3;
    }
  }
  // The difference of two draws has variance 2 sigma^2; 1809 values: +-5 % at ~3 sigma.
  EXPECT_NEAR(std::sqrt(ss / count / 2.0), 2e-4, 1e-5);
}

// The soft arm is lightly damped, as its file says: released straight, it sags under its
// own weight in its first bending mode, whose successive peaks give the damping ratio by
// the logarithmic decrement, zeta = delta / sqrt(4 pi^2 + delta^2) (Kelvin-Voigt with
// eta = 0.03 s at omega_1 ~ 10.8 rad/s: eta omega_1 / 2 ~ 0.16). The protocol asks for
// 0.05-0.3.
TEST(MujocoTwin, SoftArmIsLightlyDamped) {
  const Model m = LoadArm("soft_arm", /*gravity=*/true);
  const MujocoTwin twin(m, Exact(10));
  MujocoRun run;
  run.name = "sag";
  run.duration = 6.0;
  run.inputs = [&](double) { return Eigen::VectorXd::Zero(m.nu()).eval(); };
  const MujocoLog log = twin.Simulate(run);
  ASSERT_TRUE(log.ok) << log.error;
  const Eigen::VectorXd y = log.q_clean.col(4);  // the tip segment's dx (sag toward -x)
  const double final_value = y.tail(50).mean();
  std::vector<double> peaks;
  for (Eigen::Index k = 1; k + 1 < y.size(); ++k) {
    if (y[k] > y[k - 1] && y[k] >= y[k + 1] && y[k] > final_value) peaks.push_back(y[k] - final_value);
  }
  ASSERT_GE(peaks.size(), 2u) << "no oscillation: overdamped";
  const double delta = std::log(peaks[0] / peaks[1]);
  const double zeta = delta / std::sqrt(4 * M_PI * M_PI + delta * delta);
  EXPECT_GT(zeta, 0.05);
  EXPECT_LT(zeta, 0.3);
  std::printf("soft arm: first-mode damping ratio %.3f (log decrement %.3f)\n", zeta, delta);
}

TEST(MujocoTwin, BadTruthOptionsNameFileAndField) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "softdob_mujoco_twin_bad.yaml").string();
  std::ifstream in(ModelPath("soft_arm"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  {
    std::ofstream out(path);
    std::string bad = text;
    bad.insert(bad.find("twin:\n") + 6, "  bogus_key: 3\n");
    out << bad;
  }
  try {
    ReadMujocoTruthOptions(path, 3);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "twin.bogus_key");
    EXPECT_GT(e.line(), 20);
  }
  {
    std::ofstream out(path);
    const std::string key = "links_per_segment: 10";
    std::string bad = text;
    bad.replace(bad.find(key), key.size(), "links_per_segment: 1");
    out << bad;
  }
  EXPECT_THROW(ReadMujocoTruthOptions(path, 3), InputError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace softdob
