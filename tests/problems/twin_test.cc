#include <gtest/gtest.h>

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
  double total = 0;
  for (double r : residuals) total += r;
  EXPECT_GT(total, 1e-12);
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
