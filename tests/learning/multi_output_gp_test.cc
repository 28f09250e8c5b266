#include "learning/multi_output_gp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "learning/errors.h"
#include "learning/gp_io.h"
#include "tests/learning/test_util.h"

namespace softdob::learning {
namespace {

using testing::CompareMatrices;
using testing::MakeSyntheticData;

// Three outputs on shared inputs with different noise levels (0.05, 0.3, 0.1) and shapes.
void MakeMultiOutputData(int n, uint64_t seed, Eigen::MatrixXd* X, Eigen::MatrixXd* Y) {
  Eigen::VectorXd y0, y1, y2;
  Eigen::MatrixXd X1, X2;
  MakeSyntheticData(n, 3, 0.05, seed, X, &y0);
  std::mt19937_64 rng(seed + 100);
  std::normal_distribution<double> g(0.0, 1.0);
  Y->resize(n, 3);
  Y->col(0) = y0;
  for (int i = 0; i < n; ++i) {
    (*Y)(i, 1) = 2.0 * std::cos(3.0 * (*X)(i, 0)) + 5.0 + 0.3 * g(rng);
    (*Y)(i, 2) = (*X)(i, 1) * (*X)(i, 2) - 1.0 + 0.1 * g(rng);
  }
}

TEST(MultiOutputGpTest, EachOutputHasItsOwnHyperparameters) {
  Eigen::MatrixXd X, Y;
  MakeMultiOutputData(250, 1, &X, &Y);
  GpOptions options;
  options.fit.num_threads = 2;
  MultiOutputGp gp(options);
  const MultiOutputFitSummary s = gp.Fit(X, Y);
  ASSERT_TRUE(s.success()) << s.BriefReport();
  ASSERT_EQ(gp.output_dim(), 3);
  const Eigen::VectorXd sd = gp.noise_variances().array().sqrt();
  EXPECT_NEAR(sd[0], 0.05, 0.015);
  EXPECT_NEAR(sd[1], 0.3, 0.05);
  EXPECT_NEAR(sd[2], 0.1, 0.025);
  // Output 1 depends on x_0 only: its length scales along x_1, x_2 are much longer.
  const Eigen::VectorXd l1 = gp.hyperparameters()[1].length_scales();
  EXPECT_GT(l1[1], 5.0 * l1[0]);
  // Shared-work prediction equals each output's own prediction.
  PredictWorkspace ws;
  Eigen::VectorXd mean, var;
  const Eigen::VectorXd x = Eigen::Vector3d(0.2, -0.4, 0.7);
  gp.Predict(x, &mean, &var, &ws);
  for (int j = 0; j < 3; ++j) {
    double m, v;
    gp.exact_output(j).Predict(x.data(), &m, &v, &ws);
    EXPECT_EQ(mean[j], m);
    EXPECT_EQ(var[j], v);
  }
  // Same data, one thread: the same model.
  GpOptions serial = options;
  serial.fit.num_threads = 1;
  MultiOutputGp gp1(serial);
  gp1.Fit(X, Y);
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(CompareMatrices(gp1.hyperparameters()[j].Pack(), gp.hyperparameters()[j].Pack(), 0.0));
  }
}

TEST(MultiOutputGpTest, AppendEqualsComputeAndRefitDoesNotLoseLikelihood) {
  Eigen::MatrixXd X, Y;
  MakeMultiOutputData(120, 2, &X, &Y);
  GpOptions options;
  options.kernel = KernelType::kMatern52;
  MultiOutputGp gp(options);
  gp.Fit(X.topRows(60), Y.topRows(60));
  const std::vector<Hyperparameters> h = gp.hyperparameters();
  for (int i = 60; i < 120; ++i) gp.Append(X.row(i).transpose(), Y.row(i).transpose());
  MultiOutputGp batch(options);
  batch.Compute(X, Y, h);
  PredictWorkspace ws;
  Eigen::VectorXd m1, v1, m2, v2;
  const Eigen::VectorXd x = Eigen::Vector3d(-0.3, 0.1, 0.5);
  gp.Predict(x, &m1, &v1, &ws, true);
  batch.Predict(x, &m2, &v2, &ws, true);
  EXPECT_TRUE(CompareMatrices(m1, m2, 1e-10));
  EXPECT_TRUE(CompareMatrices(v1, v2, 1e-10));
  const Eigen::VectorXd before = gp.log_marginal_likelihoods();
  const MultiOutputFitSummary s = gp.Refit();
  ASSERT_TRUE(s.success());
  EXPECT_EQ(gp.num_samples(), 120);
  const Eigen::VectorXd after = gp.log_marginal_likelihoods();
  for (int j = 0; j < 3; ++j) EXPECT_GE(after[j], before[j] - 1e-9);
}

TEST(MultiOutputGpTest, BadInputErrors) {
  Eigen::MatrixXd X, Y;
  MakeMultiOutputData(30, 3, &X, &Y);
  MultiOutputGp gp(GpOptions{});
  Y(12, 2) = std::nan("");
  try {
    gp.Fit(X, Y);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.row(), 12);
    EXPECT_NE(std::string(e.what()).find("training row 12"), std::string::npos);
  }
  Y(12, 2) = 0.0;
  EXPECT_THROW(gp.Fit(X.topRows(1), Y.topRows(1)), DataError);
  EXPECT_THROW(gp.Fit(X, Y.topRows(29)), DataError);
  gp.Fit(X, Y);
  PredictWorkspace ws;
  Eigen::VectorXd m, v;
  EXPECT_THROW(gp.Predict(Eigen::VectorXd::Zero(2), &m, &v, &ws), DataError);
  EXPECT_THROW(gp.Predict(Eigen::Vector3d(0, std::nan(""), 0), &m, &v, &ws), DataError);
  EXPECT_THROW(gp.Append(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)), DataError);
}

// Sparse VFE fit with M = 40 of N = 400: held-out error close to the exact GP's.
// The coverage distance in each output's own length scales against a hand computation on
// three inputs: 0 at a training input; a point offset from its nearest input by half of
// output 0's first length scale and twice its second gives sqrt(0.25 + 4) for output 0, and
// the same offset in output 1's (other) length scales gives output 1's own value (catches
// the length scales not applied, applied squared, taken from the wrong output, or the
// maximum taken instead of the minimum). The sparse model measures to its inducing inputs.
TEST(MultiOutputGpTest, NearestInputDistanceIsInEachOutputsLengthScales) {
  Eigen::MatrixXd X(3, 2), Y(3, 2);
  X << 0, 0, 1, 0, 5, 5;
  Y << 0.1, -0.2, 0.3, 0.1, -0.1, 0.2;
  std::vector<Hyperparameters> h(2);
  h[0].log_signal_variance = 0.0;
  h[0].log_length_scales = Eigen::Vector2d(std::log(0.2), std::log(0.5));
  h[0].log_noise_variance = std::log(1e-2);
  h[1] = h[0];
  h[1].log_length_scales = Eigen::Vector2d(std::log(2.0), std::log(4.0));
  MultiOutputGp gp{GpOptions{}};
  gp.Compute(X, Y, h);
  EXPECT_DOUBLE_EQ(gp.NearestInputDistance(0, Eigen::Vector2d(1, 0)), 0.0);
  const Eigen::Vector2d x(1 + 0.5 * 0.2, 2 * 0.5);  // nearest input (1, 0) in output 0's scales
  EXPECT_NEAR(gp.NearestInputDistance(0, x), std::sqrt(0.25 + 4.0), 1e-12);
  EXPECT_NEAR(gp.NearestInputDistance(1, x), std::hypot(0.1 / 2.0, 1.0 / 4.0), 1e-12);
  // Far from everything: the distance grows with the offset (catches min over a subset).
  EXPECT_NEAR(gp.NearestInputDistance(1, Eigen::Vector2d(5, 13)), 2.0, 1e-12);
}

TEST(MultiOutputGpTest, SparseFitPredictsAlmostAsWellAsExact) {
  Eigen::MatrixXd X, Y, Xs, Ys;
  MakeMultiOutputData(400, 4, &X, &Y);
  MakeMultiOutputData(300, 5, &Xs, &Ys);
  GpOptions exact_options;
  exact_options.fit.restarts = 2;
  exact_options.fit.num_threads = 2;
  GpOptions sparse_options = exact_options;
  sparse_options.num_inducing = 40;
  MultiOutputGp exact(exact_options), sparse(sparse_options);
  ASSERT_TRUE(exact.Fit(X, Y).success());
  ASSERT_TRUE(sparse.Fit(X, Y).success());
  EXPECT_EQ(sparse.sparse_output(0).num_inducing(), 40);
  // A sparse model's coverage is measured to its inducing inputs: 0 at one of them.
  EXPECT_DOUBLE_EQ(sparse.NearestInputDistance(1, sparse.sparse_output(1).Inducing().row(7).transpose()), 0.0);
  PredictWorkspace ws;
  Eigen::VectorXd me, ms;
  Eigen::VectorXd se = Eigen::VectorXd::Zero(3), ss = Eigen::VectorXd::Zero(3);
  for (int i = 0; i < Xs.rows(); ++i) {
    exact.Predict(Xs.row(i).transpose(), &me, nullptr, &ws);
    sparse.Predict(Xs.row(i).transpose(), &ms, nullptr, &ws);
    se.array() += (me - Ys.row(i).transpose()).array().square();
    ss.array() += (ms - Ys.row(i).transpose()).array().square();
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(std::sqrt(ss[j] / Xs.rows()), 1.25 * std::sqrt(se[j] / Xs.rows())) << "output " << j;
  }
}

std::string TempPath(const std::string& name) {
  return (std::string(::testing::TempDir()) + "softdob_learning_" + name);
}

TEST(GpIoTest, SaveLoadRoundTripIsIdentical) {
  Eigen::MatrixXd X, Y;
  MakeMultiOutputData(100, 6, &X, &Y);
  for (int inducing : {0, 25}) {
    GpOptions options;
    options.mean = MeanType::kLinear;
    options.num_inducing = inducing;
    MultiOutputGp gp(options);
    gp.Fit(X.topRows(90), Y.topRows(90));
    for (int i = 90; i < 100; ++i) gp.Append(X.row(i).transpose(), Y.row(i).transpose());
    const std::string path = TempPath("model_" + std::to_string(inducing) + ".yaml");
    SaveGp(gp, path);
    MultiOutputGp loaded = LoadGp(path, 3, 3);
    EXPECT_EQ(loaded.is_sparse(), inducing > 0);
    EXPECT_EQ(loaded.num_samples(), 100);
    EXPECT_TRUE(CompareMatrices(loaded.log_marginal_likelihoods(), gp.log_marginal_likelihoods(), 0.0));
    PredictWorkspace ws;
    Eigen::VectorXd m1, v1, m2, v2;
    for (int i = 0; i < 20; ++i) {
      const Eigen::VectorXd x = Eigen::Vector3d::Random();
      gp.Predict(x, &m1, &v1, &ws);
      loaded.Predict(x, &m2, &v2, &ws);
      EXPECT_TRUE(CompareMatrices(m1, m2, 0.0));  // bit for bit
      EXPECT_TRUE(CompareMatrices(v1, v2, 0.0));
    }
    // The loaded model keeps learning online.
    loaded.Append(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(loaded.num_samples(), 101);
    std::remove(path.c_str());
  }
}

// The input record (issue 19): saved and loaded as written, absent from a file saved
// without one, and a record of the wrong size refused naming input.scale.
TEST(GpIoTest, InputRecordRoundTripsAndAWrongOneIsRefused) {
  Eigen::MatrixXd X, Y;
  MakeMultiOutputData(20, 3, &X, &Y);
  MultiOutputGp gp(GpOptions{});
  gp.Fit(X, Y);
  const std::string with = TempPath("record.yaml"), without = TempPath("no_record.yaml");
  SaveGp(gp, with, GpInputRecord{"qu", {1.0, 1.0, 2.5e-5}});
  SaveGp(gp, without);
  GpInputRecord r;
  LoadGp(with, 3, 3, &r);
  EXPECT_EQ(r.kind, "qu");
  EXPECT_EQ(r.scale, (std::vector<double>{1.0, 1.0, 2.5e-5}));
  LoadGp(without, 3, 3, &r);
  EXPECT_FALSE(r.recorded());
  std::ifstream in(with);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const size_t at = text.find("2.5000000000000001e-05");
  ASSERT_NE(at, std::string::npos) << text.substr(0, 600);
  text.replace(at, std::string("2.5000000000000001e-05").size(), "2.5e-05, 3");
  try {
    ParseGp(text, "bad.yaml");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: input.scale: expected 3 values"), std::string::npos) << e.what();
  }
}

// Floors on the fit (issue 19): a sine of period 0.1 on [0, 1] wants a length scale of
// ~0.06 (measured 0.064) and clean data a noise variance near the box's bottom; with
// floors at 0.3 and 1e-3 the fit stays at them. The box is a soft quadratic penalty
// (gp_fit.h), so a floor holds up to where the penalty's slope matches the likelihood's:
// 0.8 x the floor still tells a floor from none (0.5 x the floor and less without it).
TEST(MultiOutputGpTest, LengthScaleAndNoiseFloorsHold) {
  const int n = 40;
  const double floor_l = 0.3, floor_v = 1e-3;
  Eigen::MatrixXd X(n, 1), Y(n, 1);
  for (int i = 0; i < n; ++i) {
    X(i, 0) = i / (n - 1.0);
    Y(i, 0) = std::sin(2.0 * M_PI * X(i, 0) / 0.1) + 0.1 * X(i, 0);
  }
  GpOptions free;
  free.fit.restarts = 2;
  MultiOutputGp a(free);
  a.Fit(X, Y);
  GpOptions floored = free;
  floored.fit.min_length_scales = {floor_l};
  floored.min_noise_variances = {floor_v};
  MultiOutputGp b(floored);
  b.Fit(X, Y);
  const double l_free = a.hyperparameters()[0].length_scales()[0];
  const double l_floor = b.hyperparameters()[0].length_scales()[0];
  EXPECT_LT(l_free, 0.5 * floor_l) << "the data must want a short length scale for this test";
  EXPECT_GT(l_floor, 0.8 * floor_l);
  EXPECT_LT(a.noise_variances()[0], 0.1 * floor_v);
  EXPECT_GT(b.noise_variances()[0], 0.8 * floor_v);
}

TEST(GpIoTest, LoadErrorsAreClear) {
  Eigen::MatrixXd X, Y;
  MakeMultiOutputData(30, 7, &X, &Y);
  MultiOutputGp gp(GpOptions{});
  gp.Fit(X, Y);
  const std::string path = TempPath("dims.yaml");
  SaveGp(gp, path);
  try {
    LoadGp(path, 6, 3);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("saved for input dimension 3, expected 6"), std::string::npos)
        << e.what();
  }
  try {
    LoadGp(path, 3, 6);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("saved for output dimension 3, expected 6"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadGp(TempPath("does_not_exist.yaml")), DataError);
  {
    // Regression (fuzz_gp_model): a byte >= 128 inside a !!binary field crashed yaml-cpp's
    // DecodeBase64; it must be a clear DataError.
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const size_t at = text.find("!!binary \"");
    ASSERT_NE(at, std::string::npos);
    text.insert(at + 10, "\xff\xfe");
    const std::string corrupt = TempPath("corrupt_binary.yaml");
    std::ofstream(corrupt) << text;
    try {
      LoadGp(corrupt);
      FAIL();
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find("not base64"), std::string::npos) << e.what();
    }
  }
  const std::string bad = TempPath("bad.yaml");
  std::ofstream(bad) << "format: softdob-gp\nversion: 1\n";
  try {
    LoadGp(bad);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "[unclosed";
  EXPECT_THROW(LoadGp(bad), DataError);
  std::remove(path.c_str());
  std::remove(bad.c_str());
}

}  // namespace
}  // namespace softdob::learning
