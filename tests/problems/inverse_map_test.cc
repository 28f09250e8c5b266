#include <gtest/gtest.h>

#include <random>

#include "problems/inverse_map.h"
#include "problems/kinematics.h"
#include "tests/problems/test_models.h"

namespace softdob {
namespace {

TEST(InverseMap, RoundTripsExactFrames) {
  for (bool elongation : {false, true}) {
    const Model model = testing::MakeTestModel(4, elongation);
    std::mt19937_64 rng(21);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng, 2.8);
      Kinematics kin;
      CalcKinematics(model, q, &kin);
      std::vector<double> residuals;
      const Eigen::VectorXd back = InvertFrames(model, kin.R, kin.o, &residuals);
      // Closed form then Gauss-Newton on an exactly reachable frame: round-off only.
      EXPECT_TRUE(testing::MatricesNear(back, q, 1e-12)) << "elongation " << elongation;
      for (double r : residuals) EXPECT_LT(r, 1e-24);
    }
  }
}

TEST(InverseMap, StraightAndTinyBendingAreExact) {
  const Model model = testing::MakeTestModel(2, true);
  for (double eps : {0.0, 1e-12}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), eps);
    Kinematics kin;
    CalcKinematics(model, q, &kin);
    EXPECT_TRUE(testing::MatricesNear(InvertFrames(model, kin.R, kin.o), q, 1e-15));
  }
}

TEST(InverseMap, DegradesGracefullyWithNoise) {
  // Motion-capture noise of sigma_p on positions and sigma_r on orientations: the error in
  // q grows linearly with the noise (a factor 10 more noise, about 10x the error), and at
  // mocap levels (0.2 mm, 0.2 deg) stays at the sub-millimetre level.
  const Model model = testing::MakeTestModel(3, true);
  std::mt19937_64 rng(22);
  std::normal_distribution<double> normal;
  double rms[2] = {0, 0};
  const double scales[2] = {1.0, 10.0};
  for (int level = 0; level < 2; ++level) {
    double sum = 0;
    int count = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng, 2.0);
      Kinematics kin;
      CalcKinematics(model, q, &kin);
      std::vector<Eigen::Matrix3d> R = kin.R;
      std::vector<Eigen::Vector3d> o = kin.o;
      for (size_t i = 1; i < R.size(); ++i) {
        const double sp = 2e-4 * scales[level], sr = 0.2 * M_PI / 180 * scales[level];
        o[i] += sp * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        const Eigen::Vector3d w = sr * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        R[i] = R[i] * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
      }
      const Eigen::VectorXd back = InvertFrames(model, R, o);
      sum += (back - q).squaredNorm();
      count += q.size();
    }
    rms[level] = std::sqrt(sum / count);
  }
  EXPECT_LT(rms[0], 1e-3);  // [m]
  EXPECT_GT(rms[1] / rms[0], 5.0);
  EXPECT_LT(rms[1] / rms[0], 20.0);
}

}  // namespace
}  // namespace softdob

namespace softdob {
namespace {

// The TinySolver refinement (what motion-capture import uses) minimises the same cost as
// the ceres::Problem path: on noisy frames (1 mm, 1 deg: every frame unreachable, the
// refinement does real work) both land on the same minimum. 1e-10 m: both stop on the
// parameter tolerance 1e-16 relative or a gradient below 1e-18, so they agree far below
// it; a difference of the noise's size (1e-3) would mean one of them stopped early.
TEST(InverseMap, TinySolverMatchesCeresProblem) {
  for (bool elongation : {false, true}) {
    const Model model = testing::MakeTestModel(3, elongation);
    std::mt19937_64 rng(23);
    std::normal_distribution<double> normal;
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng, 2.0);
      Kinematics kin;
      CalcKinematics(model, q, &kin);
      std::vector<Eigen::Matrix3d> R = kin.R;
      std::vector<Eigen::Vector3d> o = kin.o;
      for (size_t i = 1; i < R.size(); ++i) {
        o[i] += 1e-3 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        const Eigen::Vector3d w = M_PI / 180 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        R[i] = R[i] * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
      }
      std::vector<double> r_problem, r_tiny;
      const Eigen::VectorXd a = InvertFrames(model, R, o, &r_problem, true, RefineSolver::kProblem);
      const Eigen::VectorXd b = InvertFrames(model, R, o, &r_tiny, true, RefineSolver::kTiny);
      const Eigen::VectorXd closed = InvertFrames(model, R, o, nullptr, false);
      EXPECT_TRUE(testing::MatricesNear(a, b, 1e-10)) << "elongation " << elongation;
      EXPECT_GT((closed - a).norm(), 1e-6);  // the refinement moved (else this is vacuous)
      for (size_t i = 0; i < r_tiny.size(); ++i) EXPECT_NEAR(r_tiny[i], r_problem[i], 1e-14);
    }
  }
}

// A frame set where the ceres::Problem path stalls (Ceres: "consecutive invalid steps") and
// keeps the closed form for segment 3, from the MuJoCo soft arm's pushes run (t = 0.74 s,
// `softdob_mujoco_twin --model=data/models/soft_arm.yaml --quick --experiments=pushes`,
// NAME_frames.csv: per end x, y, z [m], qx, qy, qz, qw in S_0): the TinySolver reaches a
// lower cost there (2.71e-5 against 3.27e-5), and the same cost on the other two segments.
TEST(InverseMap, TinySolverWhereTheProblemPathStalls) {
  Model model;
  model.segments.assign(3, Segment{0.1, 0.015, 0.03, false});
  const double f[21] = {-0.023800940591690849, -0.00017489930570302646, 0.096507444762755204,
                        -0.0002990528546523431, -0.21924406976760208, 0.00047375277643054044,
                        0.97566988474454608, -0.074390654160641945, 0.00029256805046233727,
                        0.1824500692041007, -0.00082905029835129876, -0.29418078427927991,
                        0.00025283280491317282, 0.95574939963988637, -0.13222279142229326,
                        0.00027198040562133698, 0.26406533489747913, 0.0015250112941524981,
                        -0.30543428973923981, -0.00060337611895515105, 0.95221174374678763};
  std::vector<Eigen::Matrix3d> R(4, Eigen::Matrix3d::Identity());
  std::vector<Eigen::Vector3d> o(4, Eigen::Vector3d::Zero());
  for (int k = 1; k <= 3; ++k) {
    const double* e = f + 7 * (k - 1);
    o[k] = Eigen::Vector3d(e[0], e[1], e[2]);
    R[k] = Eigen::Quaterniond(e[6], e[3], e[4], e[5]).normalized().toRotationMatrix();
  }
  std::vector<double> r_problem, r_tiny;
  InvertFrames(model, R, o, &r_problem, true, RefineSolver::kProblem);
  InvertFrames(model, R, o, &r_tiny, true, RefineSolver::kTiny);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(r_tiny[i], r_problem[i], 1e-14) << i;
  EXPECT_LT(r_tiny[2], 0.9 * r_problem[2]) << r_tiny[2] << " vs " << r_problem[2];
}

}  // namespace
}  // namespace softdob
