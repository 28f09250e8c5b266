#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/model_io.h"
#include "problems/scenarios.h"
#include "tests/problems/test_models.h"

namespace softdob {
namespace {

namespace fs = std::filesystem;

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("softdob_io_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // The InputError message of f(), or "" when nothing was thrown.
  template <typename F>
  std::string ErrorOf(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(IoTest, CsvRoundTripKeepsFullPrecision) {
  Eigen::MatrixXd m(3, 2);
  m << 0.1, 1.0 / 3.0, -2e-300, 1e300, 4, 5;
  const std::string path = (dir_ / "a.csv").string();
  WriteCsv(path, {"t", "x"}, m);
  const CsvTable t = ReadCsv(path);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"t", "x"}));
  EXPECT_EQ(t.data, m);
  EXPECT_EQ(t.lines, (std::vector<int>{2, 3, 4}));
}

TEST_F(IoTest, CsvErrorsNameFileLineAndColumn) {
  const std::string missing = (dir_ / "missing.csv").string();
  EXPECT_NE(ErrorOf([&] { ReadCsv(missing); }).find("missing.csv: cannot open"), std::string::npos);
  const std::string empty = Write("empty.csv", "");
  EXPECT_NE(ErrorOf([&] { ReadCsv(empty); }).find("empty file"), std::string::npos);
  const std::string header = Write("header.csv", "t,q0\n");
  EXPECT_NE(ErrorOf([&] { ReadCsv(header); }).find("at least 1 data rows, got 0"), std::string::npos);
  const std::string dup = Write("dup.csv", "t,q0,q0\n0,1,2\n");
  EXPECT_NE(ErrorOf([&] { ReadCsv(dup); }).find("dup.csv:1: q0: duplicate column"), std::string::npos);
  const std::string cells = Write("cells.csv", "t,q0\n0,1\n0.01,2,3\n");
  EXPECT_NE(ErrorOf([&] { ReadCsv(cells); }).find("cells.csv:3: expected 2 cells, got 3"),
            std::string::npos);
  const std::string word = Write("word.csv", "t,q0\n0,1\n# comment\n0.01,abc\n");
  EXPECT_NE(ErrorOf([&] { ReadCsv(word); }).find("word.csv:4: q0: not a number: 'abc'"),
            std::string::npos);
  const std::string nan = Write("nan.csv", "t,q0\n0,nan\n");
  EXPECT_NE(ErrorOf([&] { ReadCsv(nan); }).find("nan.csv:2: q0: non-finite"), std::string::npos);
  const std::string inf = Write("inf.csv", "t,q0\n0,1\n0.01,-inf\n");
  EXPECT_NE(ErrorOf([&] { ReadCsv(inf); }).find("inf.csv:3: q0: non-finite"), std::string::npos);
  const std::string empty_cell = Write("emptycell.csv", "t,q0\n0,\n");
  EXPECT_NE(ErrorOf([&] { ReadCsv(empty_cell); }).find("emptycell.csv:2: q0: not a number"),
            std::string::npos);
}

TEST_F(IoTest, TimestampsMustIncrease) {
  const CsvTable dup = ReadCsv(Write("d.csv", "t,q0\n0,1\n0.01,1\n0.01,2\n"));
  EXPECT_NE(ErrorOf([&] { CheckStrictlyIncreasing(dup, "t"); }).find("d.csv:4: t: duplicate timestamp"),
            std::string::npos);
  const CsvTable back = ReadCsv(Write("b.csv", "t,q0\n0,1\n0.02,1\n0.01,2\n"));
  EXPECT_NE(ErrorOf([&] { CheckStrictlyIncreasing(back, "t"); }).find("b.csv:4: t: timestamp"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { back.Column("u0"); }).find("u0: required column is missing"),
            std::string::npos);
  // A 1.5 s hole in a 100 Hz log (line 4) against a 1 s limit; no limit: accepted.
  const CsvTable gap = ReadCsv(Write("g.csv", "t,q0\n0,1\n0.01,1\n1.51,2\n1.52,2\n"));
  EXPECT_NO_THROW(CheckStrictlyIncreasing(gap, "t"));
  EXPECT_NO_THROW(CheckStrictlyIncreasing(gap, "t", 2.0));
  const std::string m = ErrorOf([&] { CheckStrictlyIncreasing(gap, "t", 1.0, "--max_gap"); });
  EXPECT_NE(m.find("g.csv:4: t: gap of 1.5 s after 0.01 s is longer than the limit of 1 s"),
            std::string::npos) << m;
  EXPECT_NE(m.find("--max_gap"), std::string::npos) << m;
}

TEST_F(IoTest, UnwritableFolderFailsBeforeWork) {
  const std::string file = Write("plain_file", "x");
  EXPECT_NE(ErrorOf([&] { EnsureWritableDir(file + "/sub"); }).find("--out"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { WriteFileAtomic(file + "/x.txt", "data"); }).find("cannot write"),
            std::string::npos);
}

TEST_F(IoTest, ShippedModelFilesLoadAndRoundTrip) {
  for (const char* name : {"paper_simulation.yaml", "paper_arm.yaml"}) {
    const std::string path = std::string(SOFTDOB_SOURCE_DIR) + "/data/models/" + name;
    const Model m = ReadModelFile(path);
    const std::string out = (dir_ / name).string();
    WriteModelFile(out, m);
    const Model back = ReadModelFile(out);
    EXPECT_EQ(FormatModel(back), FormatModel(m)) << name;
    EXPECT_EQ(back.quad_nodes, m.quad_nodes);
  }
  const Model sim = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml");
  const Model built = MakePaperSimulationModel();
  EXPECT_EQ(FormatModel(sim).substr(FormatModel(sim).find("segments")),
            FormatModel(built).substr(FormatModel(built).find("segments")));
  const Model arm = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_arm.yaml");
  EXPECT_EQ(arm.nq(), 9);
  EXPECT_EQ(arm.nu(), 12);
  EXPECT_DOUBLE_EQ(arm.damping(4, 4), 840.0);  // 0.84 N s/mm
  EXPECT_DOUBLE_EQ(arm.stiffness(0, 0), 4241.0);  // 4.241 N/mm
}

TEST_F(IoTest, ModelErrorsNameFileLineAndField) {
  auto err = [&](const std::string& text) {
    return ErrorOf([&] { ParseModel(text, "m.yaml"); });
  };
  const std::string ok_tail =
      "stiffness: {scalar: 3}\ndamping: {scalar: 3}\nactuation: {model: paired_torques}\n";
  EXPECT_NE(err("name: x\n" + ok_tail).find("m.yaml:1: segments: required field is missing"),
            std::string::npos);
  EXPECT_NE(err("segments:\n  - {rest_length: 0.1, radius: 0.1}\n" + ok_tail)
                .find("segments[0].mass: required field is missing"),
            std::string::npos);
  EXPECT_NE(err("segments:\n  - {rest_length: -0.1, radius: 0.1, mass: 1}\n" + ok_tail)
                .find("m.yaml:2: segments[0].rest_length: must be positive"),
            std::string::npos);
  EXPECT_NE(err("segments:\n  - {rest_length: 0.1, radius: 0.1, mass: abc}\n" + ok_tail)
                .find("segments[0].mass: expected a number, got 'abc'"),
            std::string::npos);
  EXPECT_NE(err("segments:\n  - {rest_length: 0.1, radius: 0.1, mass: 1}\n"
                "stiffness: {diagonal: [1, 2, 3]}\ndamping: {scalar: 3}\n"
                "actuation: {model: paired_torques}\n")
                .find("m.yaml:3: stiffness.diagonal: expected 2 values, got 3"),
            std::string::npos);
  EXPECT_NE(err("segments:\n  - {rest_length: 0.1, radius: 0.1, mass: 1}\n"
                "stiffness: {scalar: 3}\ndamping: {scalar: -3}\nactuation: {model: paired_torques}\n")
                .find("damping: must be positive semi-definite"),
            std::string::npos);
  EXPECT_NE(err("segments:\n  - {rest_length: 0.1, radius: 0.1, mass: 1}\n"
                "stiffness: {scalar: 3}\ndamping: {scalar: 3}\nactuation: {model: chambers}\n")
                .find("actuation.moment_slope: required field is missing"),
            std::string::npos);
  EXPECT_NE(err("segments: [\n").find("m.yaml:"), std::string::npos);
  EXPECT_NE(err("segments:\n  - {rest_length: 0.1, radius: 0.1, mass: 1}\n"
                "stiffness: {scalar: 3}\ndamping: {scalar: 3}\nactuation: {model: jets}\n")
                .find("actuation.model: expected paired_torques or chambers, got 'jets'"),
            std::string::npos);
  // Unknown keys are warnings, not errors.
  EXPECT_EQ(err("colour: blue\nsegments:\n  - {rest_length: 0.1, radius: 0.1, mass: 1}\n" + ok_tail),
            "");
}

}  // namespace
}  // namespace softdob
