// The held-out protocol (problems/mujoco_protocol.h) follows its seeds: two evaluation seeds
// give different postures, pushes, pole, table plan and motion-capture noise; one seed gives
// the same bytes twice; evaluation postures are not training postures; the columns the
// estimators read carry no truth.
#include "problems/mujoco_protocol.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "problems/csv_table.h"
#include "problems/model_io.h"
#include "problems/motion_log.h"

namespace softdob {
namespace {

namespace fs = std::filesystem;

std::string ModelPath(const std::string& arm) {
  return std::string(SOFTDOB_SOURCE_DIR) + "/data/models/" + arm + ".yaml";
}

struct Arm {
  explicit Arm(const std::string& name)
      : model(ReadModelFile(ModelPath(name))),
        twin(model, ReadMujocoTruthOptions(ModelPath(name), model.num_segments())),
        protocol(ReadMujocoProtocolOptions(ModelPath(name)).Quick()) {}
  Model model;
  MujocoTwin twin;
  MujocoProtocolOptions protocol;
};

MujocoProtocolOptions WithSeed(MujocoProtocolOptions o, uint64_t seed) {
  o.eval_seed = seed;
  return o;
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("softdob_protocol_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A 3 s holds run (1 s settle, one 2 s hold): cheap to simulate, and noise on every sample.
MujocoProtocolOptions Short(MujocoProtocolOptions o) {
  o.settle_time = 1.0;
  o.eval_holds = 1;
  o.eval_hold_time = 2.0;
  return o;
}

// The smallest distance between an evaluation input and a training input, RMS over the
// inputs in units of input_max (a posture at rest is a function of its input).
double MinDistance(const std::vector<Eigen::VectorXd>& eval,
                   const std::vector<Eigen::VectorXd>& train, double input_max) {
  double d = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& a : eval) {
    for (const Eigen::VectorXd& b : train) {
      d = std::min(d, (a - b).norm() / (input_max * std::sqrt(double(a.size()))));
    }
  }
  return d;
}

class ProtocolTest : public ::testing::TestWithParam<std::string> {};

// Every evaluation run's inputs, pushes, pole moves, table plan and mocap seed change with
// the evaluation seed; training and calibration runs do not (their seeds are their own).
// Fails if a run ignores eval_seed (the table runs and the fixed mocap seeds did).
// (A 1 s settle: the pole and table runs settle the arm for 2 settle times to place their
// obstacles, which is what this test pays for.)
TEST_P(ProtocolTest, TwoEvaluationSeedsDrawDifferentRuns) {
  const Arm arm(GetParam());
  MujocoProtocolOptions quick_settle = arm.protocol;
  quick_settle.settle_time = 1.0;
  const MujocoProtocolOptions a = WithSeed(quick_settle, EvaluationSeeds()[0]);
  const MujocoProtocolOptions b = WithSeed(quick_settle, EvaluationSeeds()[1]);
  for (const std::string name : {"holds", "pushes", "pole", "table_no_contact", "table_contact"}) {
    const std::vector<Eigen::VectorXd> ua = HeldInputs(arm.twin, a, name);
    const std::vector<Eigen::VectorXd> ub = HeldInputs(arm.twin, b, name);
    ASSERT_EQ(ua.size(), ub.size()) << name;
    for (size_t k = 0; k < ua.size(); ++k) EXPECT_GT((ua[k] - ub[k]).norm(), 0.0) << name << " " << k;
  }
  std::vector<uint64_t> mocap_a, mocap_b;
  for (const std::string& name : MujocoExperimentNames()) {
    const MujocoRun ra = MakeMujocoExperiment(arm.twin, a, name);
    const MujocoRun rb = MakeMujocoExperiment(arm.twin, b, name);
    const bool evaluation = name != "training" && name != "calibration";
    EXPECT_EQ(ra.mocap_seed != rb.mocap_seed, evaluation) << name;
    mocap_a.push_back(ra.mocap_seed);
    mocap_b.push_back(rb.mocap_seed);
    if (name == "pushes") {
      ASSERT_EQ(ra.pushes.size(), rb.pushes.size());
      for (size_t k = 0; k < ra.pushes.size(); ++k) {
        EXPECT_NE(ra.pushes[k].s, rb.pushes[k].s);
        EXPECT_NE(ra.pushes[k].force, rb.pushes[k].force);
        EXPECT_GT((ra.pushes[k].direction - rb.pushes[k].direction).norm(), 0.0);
      }
    }
    // HeldInputs (which does not simulate) gives the runs' own held inputs.
    if (name == "pole" || name.rfind("table", 0) == 0) {
      const double t = name == "pole" ? ra.poles.front().t_start : ra.duration;
      EXPECT_LT((HeldInputs(arm.twin, a, name).front() - ra.inputs(t)).norm(), 1e-9 * a.input_max) << name;
    }
    if (name == "pole") {
      ASSERT_EQ(ra.poles.size(), rb.poles.size());
      for (size_t k = 0; k < ra.poles.size(); ++k) {
        EXPECT_GT((ra.poles[k].p_start - rb.poles[k].p_start).norm(), 1e-6);
      }
    }
  }
  // Within one seed every run has noise of its own.
  std::sort(mocap_a.begin(), mocap_a.end());
  EXPECT_EQ(std::adjacent_find(mocap_a.begin(), mocap_a.end()), mocap_a.end());
  const TablePlan pa = DrawTablePlan(a), pb = DrawTablePlan(b);
  EXPECT_NE(pa.clear_fraction, pb.clear_fraction);
  for (const TablePlan& p : {pa, pb}) {
    EXPECT_GE(p.direction, 1);
    EXPECT_LE(p.direction, 4);
    EXPECT_GE(p.clear_fraction, 0.4);
    EXPECT_LE(p.clear_fraction, 0.6);
    EXPECT_GE(p.contact_fraction - p.clear_fraction, 0.2);
    EXPECT_LE(p.contact_fraction - p.clear_fraction, 0.3);
  }
}

// The same seed writes the same bytes twice (log, frames, Motive export, contacts); another
// seed writes another log (its noise differs even where the inputs are zero: the settle).
TEST_P(ProtocolTest, OneSeedGivesTheSameBytesTwice) {
  const Arm arm(GetParam());
  const MujocoProtocolOptions o = Short(WithSeed(arm.protocol, EvaluationSeeds()[0]));
  const fs::path d1 = TempDir(GetParam() + "_1"), d2 = TempDir(GetParam() + "_2"),
                 d3 = TempDir(GetParam() + "_3");
  WriteMujocoExperiments(arm.twin, o, {"holds"}, d1.string(), 1);
  WriteMujocoExperiments(arm.twin, o, {"holds"}, d2.string(), 2);
  WriteMujocoExperiments(arm.twin, WithSeed(o, EvaluationSeeds()[1]), {"holds"}, d3.string(), 1);
  for (const std::string f : {"holds_log.csv", "holds_frames.csv", "holds_motive.csv",
                              "holds_contacts.csv", "model.yaml"}) {
    const std::string b1 = ReadBytes(d1 / f);
    EXPECT_FALSE(b1.empty()) << f;
    EXPECT_EQ(b1, ReadBytes(d2 / f)) << f;
  }
  EXPECT_NE(ReadBytes(d1 / "holds_log.csv"), ReadBytes(d3 / "holds_log.csv"));
  // Over the settle (zero input in both runs) only the noise can differ.
  const CsvTable l1 = ReadCsv((d1 / "holds_log.csv").string());
  const CsvTable l3 = ReadCsv((d3 / "holds_log.csv").string());
  EXPECT_GT((l1.Columns("q").topRows(50) - l3.Columns("q").topRows(50)).norm(), 0.0);
  EXPECT_EQ((l1.Columns("q_clean").topRows(50) - l3.Columns("q_clean").topRows(50)).norm(), 0.0);
  for (const fs::path& d : {d1, d2, d3}) fs::remove_all(d);
}

// Every posture held in an evaluation run, for every evaluation seed, is at least 0.1
// input_max (RMS over the inputs) from every training hold, the richer protocol's 64 random
// holds included. 0.1: two independent uniform inputs differ by sqrt(1/6) ~ 0.41 of their
// range RMS; the patterns' (0 or input_max per chamber) nearest random input is ~0.3 away.
// Fails if an evaluation run reused the training seed's stream or a training pattern.
TEST_P(ProtocolTest, EvaluationPosturesAreNotTrainingPostures) {
  const Arm arm(GetParam());
  MujocoProtocolOptions train = arm.protocol;
  train.training_random_holds = 64;
  const std::vector<Eigen::VectorXd> training = HeldInputs(arm.twin, train, "training");
  ASSERT_EQ(training.size(), 73u);
  for (uint64_t seed : EvaluationSeeds()) {
    MujocoProtocolOptions o = WithSeed(ReadMujocoProtocolOptions(ModelPath(GetParam())), seed);
    for (const std::string name : {"holds", "pushes", "pole", "table_no_contact", "table_contact"}) {
      const double d = MinDistance(HeldInputs(arm.twin, o, name), training, o.input_max);
      EXPECT_GE(d, 0.1) << GetParam() << " seed " << seed << " " << name;
    }
  }
  // The control: a training hold is at distance 0 from itself.
  EXPECT_EQ(MinDistance({training[3]}, training, arm.protocol.input_max), 0.0);
}

// What an estimator reads of a twin log (ReadMotionLog: t, q, u) is the same when every
// truth column (f_ext, p_ext, q_clean) is zeroed, and its q is the noisy motion-capture q,
// not the clean one. Fails if q were written from the exact frames, or a reader took truth.
TEST_P(ProtocolTest, TheEstimatorsColumnsCarryNoTruth) {
  const Arm arm(GetParam());
  const MujocoProtocolOptions o = Short(WithSeed(arm.protocol, EvaluationSeeds()[0]));
  const fs::path d = TempDir(GetParam() + "_truth");
  WriteMujocoExperiments(arm.twin, o, {"holds"}, d.string(), 1);
  const std::string path = (d / "holds_log.csv").string();
  CsvTable table = ReadCsv(path);
  const int nq = arm.model.nq(), nu = arm.model.nu();
  const MotionLog log = ReadMotionLog(path, nq, nu);
  const Eigen::MatrixXd q_clean = table.Columns("q_clean");
  const double rms = (log.q - q_clean).norm() / std::sqrt(double(log.q.size()));
  EXPECT_GT(rms, 1e-6) << "q equals the clean q: the log carries no mocap noise";
  int zeroed = 0;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string& name = table.columns[c];
    if (name.rfind("f_ext", 0) == 0 || name.rfind("p_ext", 0) == 0 || name.rfind("q_clean", 0) == 0) {
      table.data.col(c).setZero();
      ++zeroed;
    }
  }
  EXPECT_EQ(zeroed, 3 + 3 + nq);
  const std::string blind = (d / "blind_log.csv").string();
  WriteCsv(blind, table.columns, table.data);
  const MotionLog other = ReadMotionLog(blind, nq, nu);
  EXPECT_EQ(log.t, other.t);
  EXPECT_EQ(log.q, other.q);
  EXPECT_EQ(log.u, other.u);
  fs::remove_all(d);
}

INSTANTIATE_TEST_SUITE_P(Arms, ProtocolTest, ::testing::Values("paper_arm", "soft_arm"));

TEST(Protocol, EvaluationSeedsAreNoneOfTheOtherSeeds) {
  const MujocoProtocolOptions o;
  for (uint64_t s : EvaluationSeeds()) {
    EXPECT_NE(s, o.training_seed);
    EXPECT_NE(s, o.calibration_seed);
    for (uint64_t t : TuningSeeds()) EXPECT_NE(s, t);
  }
  EXPECT_EQ(o.eval_seed, EvaluationSeeds()[0]);
}

}  // namespace
}  // namespace softdob
