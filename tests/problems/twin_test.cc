#include <gtest/gtest.h>

#include <cmath>

#include "problems/dynamics.h"
#include "problems/inverse_map.h"
#include "problems/kinematics.h"
#include "problems/model_io.h"
#include "problems/statics.h"
#include "problems/twin.h"
#include "tests/problems/test_models.h"

namespace softdob {
namespace {

Eigen::VectorXd ChamberPressures(double chamber1, double chamber2) {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(12);
  for (int i = 0; i < 3; ++i) {
    p[4 * i] = chamber1;
    p[4 * i + 1] = chamber2;
  }
  return p;
}

TEST(Twin, NominalModelMatchesTheShippedFile) {
  const Model file = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_arm.yaml");
  EXPECT_EQ(FormatModel(MakePaperArmModel()), FormatModel(file));
}

TEST(Twin, WithoutItsExtraEffectsTheTruthIsTheNominalModel) {
  const Twin twin = MakeTwin(TwinOptions::Nominal());
  Model truth = twin.truth;
  truth.name = twin.nominal.name;
  EXPECT_EQ(FormatModel(truth), FormatModel(twin.nominal));
  TwinRun run;
  run.pressures = StepSignal(0.1, ChamberPressures(0, 0), ChamberPressures(1e5, 5e4));
  run.breakpoints = {0.1};
  run.options.duration = 1.0;
  const TwinLog log = SimulateTwin(twin, run);
  ASSERT_TRUE(log.ok) << log.error;
  // Noise-free mocap of the nominal model maps back to its own coordinates.
  EXPECT_TRUE(testing::MatricesNear(log.q, log.truth.q_true, 1e-11));
}

TEST(Twin, TheTruthIsNotPccButSettlesNearTheNominalPrediction) {
  TwinOptions o;
  o.mocap_position_noise = 0;
  o.mocap_rotation_noise = 0;
  const Twin twin = MakeTwin(o);
  EXPECT_EQ(twin.truth.num_segments(), 12);
  const Eigen::VectorXd p = ChamberPressures(1e5, 1e5);
  TwinRun run;
  run.pressures = StepSignal(0.0, p, p);
  run.options.duration = 3.0;
  const TwinLog log = SimulateTwin(twin, run);
  ASSERT_TRUE(log.ok) << log.error;
  const Eigen::Index k = log.t.size() - 1;
  // The frames at the physical segment ends are not exactly reachable by 3 PCC segments.
  Kinematics kin;
  CalcKinematics(twin.truth, Eigen::VectorXd(log.truth.q_true.row(k).transpose()), &kin);
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> pos;
  for (int i = 0; i <= 3; ++i) {
    R.push_back(kin.R[twin.truth_frame_of(i)]);
    pos.push_back(kin.o[twin.truth_frame_of(i)]);
  }
  std::vector<double> residuals;
  const Eigen::VectorXd q = InvertFrames(twin.nominal, R, pos, &residuals);
  // How far from PCC, derived (small angles; the bending is planar: chambers 1 and 2 at
  // the same pressure). A physical segment of length L whose sub-segments bend by theta_j
  // over lengths L_j (total Theta) has its tip at the lateral offset
  //     x = sum_j L_j (Phi_{j-1} + theta_j / 2),   Phi_j = theta_1 + ... + theta_j,
  // while every PCC arc with the tip's orientation (any length dL) has its tip on the chord
  // at angle Theta / 2: the frame is off that line by Delta = x - L Theta / 2, which is 0
  // exactly when the curvature is constant (theta_j proportional to L_j). InvertFrames'
  // residual is 1/2 (|dt / L0|^2 + |dR|_F^2 / 2); tilting the arc by delta trades
  // (e - delta / 2)^2 against delta^2 (e = Delta / L0), least at delta = 0.4 e:
  //     residual = 1/2 (0.64 + 0.16) e^2 = 0.4 e^2.
  // A PCC truth gives Delta = 0 and a residual ~1e-32 (roundoff). Here the sub-segments'
  // stiffness falls from base to tip (TwinOptions::stiffness_variation = 0.4: k_j ratios
  // 1.2 : 1.07 : 0.93 : 0.8) under the same chamber moment, so theta_j ~ L_j / k_j grows
  // towards the tip: that alone gives Delta_k = -0.042 L Theta (e_k = Delta_k / L0 below,
  // from TwinOptions), gravity and stiffening add ~20 %.
  const Eigen::VectorXd q_true = log.truth.q_true.row(k).transpose();
  const int N = twin.options.subsegments;
  ASSERT_EQ(N, 4);
  for (int i = 0; i < 3; ++i) {
    const double L0 = twin.nominal.segments[i].rest_length;
    Eigen::Vector2d bend = Eigen::Vector2d::Zero();  // the bending plane
    for (int j = 0; j < N; ++j) bend += q_true.segment<2>(twin.truth.offset(i * N + j));
    bend.normalize();
    double x = 0, L = 0, Phi = 0, x_k = 0, Phi_k = 0, compliance = 0;
    for (int j = 0; j < N; ++j) {
      const int sub = i * N + j;
      L += twin.truth.segments[sub].rest_length + q_true[twin.truth.offset(sub) + 2];
      // The stated stiffness profile (twin.h): k_j ~ 1 + v (1/2 - j / (N - 1)).
      compliance += 1.0 / (1.0 + twin.options.stiffness_variation * (0.5 - j / (N - 1.0)));
    }
    for (int j = 0; j < N; ++j) {
      const int sub = i * N + j, a = twin.truth.offset(sub);
      const double Lj = twin.truth.segments[sub].rest_length + q_true[a + 2];
      const double theta = q_true.segment<2>(a).dot(bend) / twin.truth.segments[sub].radius;
      x += Lj * (Phi + theta / 2);
      Phi += theta;
      // Per unit Theta, theta_j in proportion to L_j / k_j (equal L_j up to the dL's).
      const double theta_k =
          1.0 / ((1.0 + twin.options.stiffness_variation * (0.5 - j / (N - 1.0))) * compliance);
      x_k += (Lj / L) * (Phi_k + theta_k / 2);
      Phi_k += theta_k;
    }
    const double e = (x - L * Phi / 2) / L0;
    const double e_k = (x_k - 0.5) * Phi * L / L0;
    // -0.041 L Theta: the L_j differ by their dL.
    EXPECT_NEAR(e_k / (Phi * L / L0), -0.042, 0.002) << "segment " << i;
    // The truth departs from PCC, in the same sense, by at least half of what the stiffness
    // profile explains (measured 1.17 - 1.19 times it: e = -0.0055, -0.0070, -0.0071 for
    // Theta = 0.11, 0.13, 0.14).
    EXPECT_GT(e / e_k, 0.5) << "segment " << i;
    EXPECT_LT(e / e_k, 2.0) << "segment " << i;
    // InvertFrames' residual is that departure's (measured 0.98 of 0.4 e^2; the rest is
    // the small-angle approximation and the sub-segments' out-of-plane coordinates).
    EXPECT_NEAR(residuals[i] / (0.4 * e * e), 1.0, 0.1) << "segment " << i;
  }
  // The nominal static model does not explain the truth's steady state exactly (the
  // reality gap the GP must learn), yet it is close: the gap is a fraction of the
  // actuation force.
  Eigen::VectorXd G, elastic;
  Eigen::MatrixXd A;
  CalcGravityForces(twin.nominal, q, &G);
  CalcActuationMatrix(twin.nominal, q, &A);
  CalcElasticForces(twin.nominal, q, &elastic);
  const Eigen::VectorXd gap = elastic + G - A * p;
  EXPECT_GT(gap.norm(), 1e-3);
  EXPECT_LT(gap.norm(), 0.5 * (A * p).norm());
}

}  // namespace
}  // namespace softdob
