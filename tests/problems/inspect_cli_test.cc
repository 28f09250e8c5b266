// End-to-end tests of softdob_inspect (a model evaluated at one configuration, printed as
// JSON): the documented keys, values that follow from the model file (lengths, radius,
// mass), agreement with the library and with finite differences, bad input exits 2.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <set>

#include "problems/dynamics.h"
#include "problems/kinematics.h"
#include "problems/model_io.h"
#include "tests/estimation/cli_test_util.h"

namespace softdob {
namespace {

using testing::CommandResult;
using testing::ReadText;
using testing::RunCommand;
using testing::SourcePath;

const std::string kModel = SourcePath("data/models/paper_simulation.yaml");

class InspectCliTest : public testing::CliTest {
 protected:
  nlohmann::json Inspect(const std::string& args) {
    const CommandResult r = RunCommand(std::string(SOFTDOB_INSPECT_BIN) + " " + args, dir_);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return nlohmann::json::parse(r.out);
  }
  // The model file with `from` replaced by `to` everywhere.
  std::string Edited(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = ReadText(kModel);
    size_t n = 0;
    for (size_t p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size())) {
      text.replace(p, from.size(), to);
      ++n;
    }
    EXPECT_EQ(n, 3u) << from;  // once per segment
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
};

Eigen::MatrixXd Mat(const nlohmann::json& j) {
  Eigen::MatrixXd m(j.size(), j[0].size());
  for (size_t r = 0; r < j.size(); ++r) {
    for (size_t c = 0; c < j[r].size(); ++c) m(r, c) = j[r][c].get<double>();
  }
  return m;
}

Eigen::VectorXd Vec(const nlohmann::json& j) {
  Eigen::VectorXd v(j.size());
  for (size_t i = 0; i < j.size(); ++i) v[i] = j[i].get<double>();
  return v;
}

std::string QArg(const Eigen::VectorXd& q, const char* flag = "--q") {
  std::ostringstream s;
  s.precision(17);
  s << flag << "=";
  for (Eigen::Index i = 0; i < q.size(); ++i) s << (i ? "," : "") << q[i];
  return s.str();
}

// The straight posture of the paper's simulation model (3 segments of 0.1 m, radius
// 0.1 m, 0.1 kg, paired torques, hanging): the values follow from the model file alone.
TEST_F(InspectCliTest, StraightPostureFollowsFromTheModelFile) {
  const nlohmann::json j = Inspect("--model=" + kModel + " --q=0,0,0,0,0,0 --point=3:1");
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  // The documented keys (catches a key renamed or dropped).
  EXPECT_EQ(keys, (std::set<std::string>{"model", "T_tip", "segment_frames", "B", "G", "Cqd", "A",
                                         "p", "Jv"}));
  EXPECT_EQ(j["model"], "paper_simulation");
  // Straight along z: frames at the cumulative rest lengths 0, 0.1, 0.2, 0.3 m with the
  // base's orientation. Catches a wrong length read, a frame missing (4 for 3 segments),
  // or T written column-major.
  ASSERT_EQ(j["segment_frames"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
    expected(2, 3) = 0.1 * i;
    EXPECT_NEAR((Mat(j["segment_frames"][i]) - expected).norm(), 0.0, 1e-12) << i;
  }
  EXPECT_NEAR((Mat(j["T_tip"]) - Mat(j["segment_frames"][3])).norm(), 0.0, 0.0);
  EXPECT_NEAR((Vec(j["p"]) - Eigen::Vector3d(0, 0, 0.3)).norm(), 0.0, 1e-12);
  // Hanging straight is an equilibrium: G = 0; no --qd: Cqd = 0.
  EXPECT_LT(Vec(j["G"]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(Vec(j["Cqd"]).cwiseAbs().maxCoeff(), 0.0);
  // Paired torques at q = 0: A_i = J_i^T = [[0, -1/d], [1/d, 0]] per segment with the
  // file's radius d = 0.1 m (catches A transposed or the radius not read).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  for (int i = 0; i < 3; ++i) {
    A(2 * i, 2 * i + 1) = -10.0;
    A(2 * i + 1, 2 * i) = 10.0;
  }
  EXPECT_NEAR((Mat(j["A"]) - A).norm(), 0.0, 1e-12) << Mat(j["A"]);
  // B: symmetric positive definite (a mass matrix).
  const Eigen::MatrixXd B = Mat(j["B"]);
  EXPECT_NEAR((B - B.transpose()).norm(), 0.0, 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(B).eigenvalues().minCoeff(), 0.0);
}

// The model file's numbers reach the output: twice the mass doubles B and G and leaves the
// kinematics and A; half the radius doubles A and the curvature of the same q.
TEST_F(InspectCliTest, ValuesScaleWithTheModelFile) {
  const std::string q = "--q=0.01,-0.02,0.015,0.005,-0.01,0.02 --point=2:0.5";
  const nlohmann::json base = Inspect("--model=" + kModel + " " + q);
  const nlohmann::json heavy = Inspect("--model=" + Edited("heavy.yaml", "mass: 0.1", "mass: 0.2") + " " + q);
  EXPECT_NEAR((Mat(heavy["B"]) - 2.0 * Mat(base["B"])).norm(), 0.0, 1e-12 * Mat(base["B"]).norm());
  EXPECT_NEAR((Vec(heavy["G"]) - 2.0 * Vec(base["G"])).norm(), 0.0, 1e-12 * Vec(base["G"]).norm());
  EXPECT_EQ(heavy["T_tip"], base["T_tip"]);
  EXPECT_EQ(heavy["A"], base["A"]);
  EXPECT_GT(Vec(base["G"]).norm(), 1e-3);  // bent: gravity acts (else the check is vacuous)
  const nlohmann::json thin =
      Inspect("--model=" + Edited("thin.yaml", "radius: 0.1", "radius: 0.05") + " --q=0,0,0,0,0,0");
  const nlohmann::json straight = Inspect("--model=" + kModel + " --q=0,0,0,0,0,0");
  EXPECT_NEAR((Mat(thin["A"]) - 2.0 * Mat(straight["A"])).norm(), 0.0, 1e-12);
}

// A bent posture: every key equals the library's value (to the 17 digits JSON carries),
// and Jv equals central differences of p computed by softdob_inspect itself.
TEST_F(InspectCliTest, BentPostureMatchesLibraryAndFiniteDifferences) {
  Eigen::VectorXd q(6), qd(6);
  q << 0.01, -0.02, 0.015, 0.005, -0.01, 0.02;
  qd << 0.1, 0.05, -0.2, 0.1, 0.0, -0.05;
  const nlohmann::json j = Inspect("--model=" + kModel + " " + QArg(q) + " " + QArg(qd, "--qd") +
                                   " --point=2:0.5");
  const Model model = ReadModelFile(kModel);
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  DynamicsTerms terms;
  CalcDynamicsTerms(model, q, qd, &terms);
  Eigen::Matrix3Xd jv;
  const Eigen::Vector3d p = CalcBodyPoint(model, q, kin, 1, 0.5, &jv);
  // Catches a key filled from another quantity, qd not passed to Cqd, the wrong point.
  EXPECT_NEAR((Mat(j["B"]) - terms.B).norm(), 0.0, 1e-15);
  EXPECT_NEAR((Vec(j["G"]) - terms.G).norm(), 0.0, 1e-15);
  EXPECT_NEAR((Vec(j["Cqd"]) - terms.Cqd).norm(), 0.0, 1e-15);
  EXPECT_NEAR((Mat(j["A"]) - terms.A).norm(), 0.0, 1e-15);
  EXPECT_NEAR((Vec(j["p"]) - p).norm(), 0.0, 1e-15);
  EXPECT_NEAR((Mat(j["Jv"]) - jv).norm(), 0.0, 1e-15);
  const Eigen::MatrixXd T = Mat(j["T_tip"]);
  EXPECT_NEAR((T.topRightCorner(3, 1) - kin.o.back()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((T.topLeftCorner(3, 3) - kin.R.back()).norm(), 0.0, 1e-15);
  EXPECT_GT(Vec(j["Cqd"]).norm(), 0.0);
  // Cqd is quadratic in qd: 2 qd gives 4 Cqd (catches Cqd linear in qd, or qd ignored).
  const nlohmann::json j2 = Inspect("--model=" + kModel + " " + QArg(q) + " " +
                                    QArg(2.0 * qd, "--qd"));
  EXPECT_NEAR((Vec(j2["Cqd"]) - 4.0 * Vec(j["Cqd"])).norm(), 0.0, 1e-12 * Vec(j["Cqd"]).norm());
  // Jv = dp/dq by central differences of the tool's own p (h = 1e-6 m: truncation
  // ~h^2 |p'''| ~ 1e-10, rounding ~1e-16 / h ~ 1e-10). Catches a Jacobian of another
  // point or transposed columns.
  const double h = 1e-6;
  Eigen::Matrix3Xd fd(3, 6);
  for (int i = 0; i < 6; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Eigen::VectorXd pp = Vec(Inspect("--model=" + kModel + " " + QArg(qp) + " --point=2:0.5")["p"]);
    const Eigen::VectorXd pm = Vec(Inspect("--model=" + kModel + " " + QArg(qm) + " --point=2:0.5")["p"]);
    fd.col(i) = (pp - pm) / (2 * h);
  }
  EXPECT_LT((fd - Mat(j["Jv"])).cwiseAbs().maxCoeff(), 1e-8) << "fd\n" << fd << "\nJv\n" << Mat(j["Jv"]);
}

TEST_F(InspectCliTest, BadInputExits2NamingTheFlagOrFile) {
  struct Case {
    std::string args, needle;
  };
  const std::string m = "--model=" + kModel;
  for (const Case& c : {Case{m + " --q=0,0,0,0,0", "--q: expected 6 values, got 5"},
                        Case{m + " --q=0,0,x,0,0,0", "not a number: 'x'"},
                        Case{m + " --q=0,0,0,0,0,0 --qd=1,2", "--qd"},
                        Case{m + " --q=0,0,0,0,0,0 --point=4:0.5", "--point"},
                        Case{m + " --q=0,0,0,0,0,0 --point=2:1.5", "--point"},
                        Case{m, "--q"},
                        Case{"--q=0,0,0,0,0,0", "--model"},
                        Case{"--model=" + Path("none.yaml") + " --q=0", Path("none.yaml")}}) {
    const CommandResult r = RunCommand(std::string(SOFTDOB_INSPECT_BIN) + " " + c.args, dir_);
    // Catches bad input evaluated anyway (0, JSON on stdout) or a crash (-1, 134).
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << c.args;
  }
}

}  // namespace
}  // namespace softdob
