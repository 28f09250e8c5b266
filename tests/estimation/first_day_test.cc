// Issue 22, "a researcher's first day on their own arm": defaults scaled by the data on a
// torque-input arm (the soft MuJoCo arm, N m) and a pressure-input arm (softdob_twin, Pa),
// the calibration's warning on short holds and its window flag, repeatable --point, and the
// per-contact table against a hand-checked twin log. Each assertion says what wrong code
// it catches.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include "estimation/estimate_covariance.h"
#include "estimation/estimator.h"
#include "estimation/estimator_io.h"
#include "estimation/evaluation.h"
#include "estimation/input_scales.h"
#include "problems/csv_table.h"
#include "problems/kinematics.h"
#include "problems/model_io.h"
#include "problems/motion_log.h"
#include "problems/mujoco_twin.h"
#include "problems/signals.h"
#include "tests/estimation/cli_test_util.h"

namespace softdob {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCommand;
using testing::SourcePath;

const std::string kGolden = SourcePath("tests/data/estimate_golden");
const std::string kSoftArm = SourcePath("data/models/soft_arm.yaml");

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(testing::ReadText(path));
}

// A commanded step program: `holds` holds of hold_time s, values in [-amplitude, amplitude].
Eigen::MatrixXd StepProgram(int nu, int holds, int samples_per_hold, double amplitude,
                            uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-amplitude, amplitude);
  Eigen::MatrixXd u(holds * samples_per_hold, nu);
  for (int h = 0; h < holds; ++h) {
    Eigen::RowVectorXd v(nu);
    for (int j = 0; j < nu; ++j) v[j] = U(rng);
    for (int k = 0; k < samples_per_hold; ++k) u.row(h * samples_per_hold + k) = v;
  }
  return u;
}

TEST(InputScales, ToleranceFollowsTheInputsRangeAndNoise) {
  // Torques (N m) and pressures (Pa) of the same program shape: the tolerance is the same
  // fraction of each (an absolute default, the old 1, would be 1 for both).
  Eigen::MatrixXd torque = StepProgram(6, 5, 50, 0.06, 1);
  const InputScale ts = CalcInputScale(torque);
  EXPECT_GT(ts.range, 0.06);
  EXPECT_EQ(ts.noise_sd, 0.0);  // a step program: the MAD of second differences is 0
  EXPECT_DOUBLE_EQ(HoldToleranceFromData(ts), 1e-3 * ts.range);
  const Eigen::MatrixXd pressure = 1e5 / 0.12 * (torque.array() + 0.06).matrix();
  const InputScale ps = CalcInputScale(pressure);
  EXPECT_NEAR(HoldToleranceFromData(ps) / HoldToleranceFromData(ts), 1e5 / 0.12, 1e-6 * 1e5 / 0.12);
  // A measured torque with sensor noise (sd 1e-3 N m): 8 sd, not 1e-3 of the range
  // (catches a tolerance that ignores the noise: every sample would end a hold).
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1e-3);
  for (Eigen::Index k = 0; k < torque.size(); ++k) torque.data()[k] += n(rng);
  const double tol = HoldToleranceFromData(CalcInputScale(torque));
  EXPECT_NEAR(tol, 8e-3, 1.5e-3);
  // A given value is used as is; a negative one is bad input.
  EXPECT_EQ(ResolveHoldTolerance(0.5, ts, "--u_tol"), 0.5);
  EXPECT_THROW(ResolveHoldTolerance(-1.0, ts, "--u_tol"), InputError);
  // The warning names the merge (catches no warning for the old default on N m).
  EXPECT_NE(HoldToleranceWarning(1.0, ts, "x").find("the whole log is one hold"), std::string::npos);
  EXPECT_EQ(HoldToleranceWarning(HoldToleranceFromData(ts), ts, "x"), "");
}

class FirstDayTest : public testing::CliTest {
 protected:
  CommandResult Estimate(const std::string& name, const std::string& args) {
    return RunCommand(std::string(SOFTDOB_ESTIMATE_BIN) + " --plots=false --out=" + Path(name) +
                          " " + args, dir_);
  }
  CommandResult LearnPsi(const std::string& name, const std::string& args) {
    return RunCommand(std::string(SOFTDOB_LEARN_PSI_BIN) + " --out=" + Path(name) + " " + args, dir_);
  }
  // The soft MuJoCo arm (paired torques, N m; 4 links per segment to keep the test short)
  // holding `values` for hold_time s each after 1 s at rest, written as NAME_log.csv (and
  // NAME_contacts.csv) as softdob_mujoco_twin does.
  void WriteTorqueLog(const std::string& name, const std::vector<Eigen::VectorXd>& values,
                      double hold_time, const std::vector<PointPush>& pushes = {}) {
    WriteTorqueLog(name, values, std::vector<double>(values.size(), hold_time), pushes);
  }
  void WriteTorqueLog(const std::string& name, const std::vector<Eigen::VectorXd>& values,
                      const std::vector<double>& hold_times, const std::vector<PointPush>& pushes = {}) {
    const Model model = ReadModelFile(kSoftArm);
    MujocoTruthOptions truth = ReadMujocoTruthOptions(kSoftArm, model.num_segments());
    truth.links_per_segment = 4;
    const MujocoTwin twin(model, truth);
    std::vector<double> times;
    std::vector<Eigen::VectorXd> u = {Eigen::VectorXd::Zero(model.nu())};
    times.push_back(0.0);
    double t = 1.0;
    for (size_t h = 0; h < values.size(); ++h) {
      times.push_back(t);
      u.push_back(values[h]);
      t += hold_times[h];
    }
    MujocoRun run;
    run.name = name;
    run.inputs = SequenceSignal(times, u);
    run.duration = t;
    run.pushes = pushes;
    const MujocoLog log = twin.Simulate(run);
    ASSERT_TRUE(log.ok) << log.error;
    WriteCsv(Path(name + "_log.csv"), MujocoLogColumns(model), MujocoLogTable(log));
    WriteCsv(Path(name + "_contacts.csv"), MujocoContactColumns(), MujocoContactTable(log.contacts));
  }
  // n torque holds of the soft arm's range (0.06 N m), a fixed pattern.
  static std::vector<Eigen::VectorXd> TorqueHolds(int n) {
    std::vector<Eigen::VectorXd> v;
    for (int h = 0; h < n; ++h) {
      Eigen::VectorXd u(6);
      for (int j = 0; j < 6; ++j) u[j] = 0.05 * std::sin(1.3 * h + 0.7 * j + 0.4);
      v.push_back(u);
    }
    return v;
  }
};

// --calibration_u_tolerance from the data on the torque arm: the holds are found; the old
// absolute default (1, sized for Pa) merges the whole log into one hold and now says so.
TEST_F(FirstDayTest, TorqueArmCalibrationFindsItsHolds) {
  WriteTorqueLog("cal", TorqueHolds(4), 5.0);
  const std::string args = "--model=" + kSoftArm + " --log=" + Path("cal_log.csv") +
                           " --calibration_log=" + Path("cal_log.csv") +
                           " --observer=constant --gamma0=2 --calibration_motion=false --localise=false";
  const CommandResult from_data = Estimate("data", args);
  ASSERT_EQ(from_data.exit_code, 0) << from_data.err;
  const nlohmann::json c = ReadJson(Path("data/summary.json"))["detection"]["calibration"];
  // Each 5 s hold leaves 2.5 s after 2.5 s of settling, above the 2 s window (4 / gamma):
  // 4 windows (catches a tolerance too coarse for N m, which merges holds: fewer windows).
  EXPECT_EQ(c["hold_windows"], 4) << c.dump(1);
  EXPECT_EQ(c["holds"], 4) << c.dump(1);  // the first 0.99 s at rest: shorter than the settle
  EXPECT_DOUBLE_EQ(c["hold_required_s"].get<double>(), 4.5);
  // 1e-3 of the range of u (catches the old absolute 1).
  const CsvTable log = ReadCsv(Path("cal_log.csv"));
  const double tol = HoldToleranceFromData(CalcInputScale(log.Columns("u")));
  EXPECT_LT(tol, 1e-3);
  EXPECT_DOUBLE_EQ(c["u_tolerance"].get<double>(), tol);
  // The old default: one hold for the whole log, and a warning saying so.
  const CommandResult old = Estimate("old", args + " --calibration_u_tolerance=1");
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_EQ(ReadJson(Path("old/summary.json"))["detection"]["calibration"]["hold_windows"], 1);
  EXPECT_NE(old.err.find("the whole log is one hold"), std::string::npos) << old.err;
}

// Holds too short for this gamma: a warning naming the length they need and its parts
// (catches a silent calibration on 1 of 4 holds, the "1 of 11 counted"); the window
// is a flag (catches --calibration_min_window ignored).
TEST_F(FirstDayTest, ShortHoldsWarnAndTheWindowIsAFlag) {
  WriteTorqueLog("short", TorqueHolds(4), 4.0);
  WriteTorqueLog("cal", TorqueHolds(4), std::vector<double>{6.0, 4.0, 4.0, 4.0});
  const std::string base = "--model=" + kSoftArm + " --observer=constant --gamma0=2 "
                           "--calibration_motion=false --localise=false";
  auto args = [&](const std::string& log) {
    return base + " --log=" + Path(log) + " --calibration_log=" + Path(log);
  };
  // 4 s holds at gamma = 2: 2.5 s settle + 2 s window = 4.5 s: no window at all, exit 2
  // naming the need.
  const CommandResult none = Estimate("none", args("short_log.csv"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("a hold must last 4.5 s"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("--calibration_min_window"), std::string::npos) << none.err;
  // One 6 s hold and three of 4 s: 1 of 4 holds counts; a warning says why.
  const CommandResult one = Estimate("one", args("cal_log.csv"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(ReadJson(Path("one/summary.json"))["detection"]["calibration"]["hold_windows"], 1);
  EXPECT_NE(one.err.find("1 of 4 holds"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("a hold must last 4.5 s: 2.5 s of settling"), std::string::npos) << one.err;
  // --calibration_min_window=1.4: the 4 s holds (3.99 s for the log's last) leave 1.49 s:
  // every hold counts, and no warning.
  const CommandResult window = Estimate("window", args("cal_log.csv") + " --calibration_min_window=1.4");
  ASSERT_EQ(window.exit_code, 0) << window.err;
  EXPECT_EQ(ReadJson(Path("window/summary.json"))["detection"]["calibration"]["hold_windows"], 4);
  EXPECT_DOUBLE_EQ(ReadJson(Path("window/summary.json"))["detection"]["calibration"]["hold_required_s"].get<double>(), 3.9);
  EXPECT_EQ(window.err.find("holds (u within"), std::string::npos) << window.err;
}

// softdob_learn_psi's --u_tol from the data on the torque arm: a steady state per hold; the
// old absolute 1 N m made the log one hold (fewer than 2 steady states: exit 4) and warns.
TEST_F(FirstDayTest, TorqueArmLearnPsiFindsItsHolds) {
  WriteTorqueLog("train", TorqueHolds(3), 5.0);
  const std::string args = "--model=" + kSoftArm + " --log=" + Path("train_log.csv") +
                           " --gamma0=2 --eps=3e-3 --filter=0.5 --dwell=2 --gp_input=u --restarts=1";
  const CommandResult r = LearnPsi("data", args);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = ReadJson(Path("data/summary.json"));
  EXPECT_GE(j["samples"].get<int>(), 3) << j["holds"].dump(1);  // catches merged holds
  EXPECT_EQ(j["u_tolerance_from_data"], true);
  EXPECT_LT(j["u_tolerance"].get<double>(), 1e-3);  // catches the old absolute 1
  // --gp_u_scale from the data: 1 / the range of u, O(10) per N m (catches the Pa-sized 1e-5).
  EXPECT_GT(j["gp_u_scale"].get<double>(), 5.0);
  const CommandResult old = LearnPsi("old", args + " --u_tol=1");
  EXPECT_EQ(old.exit_code, 4) << old.out;
  EXPECT_NE(old.err.find("the whole log is one hold"), std::string::npos) << old.err;
}

// The estimate's own record of what ran: with --observer=learned and the GP of the test above
// (recorded input u) but no --gp_input (default q), summary.json and the report say u and
// name the learned observer (they said "constant gamma0 = 2" and "gp_input: q (default)":
// catches the flag's default reported instead of gp.yaml's record).
TEST_F(FirstDayTest, TheSummaryNamesTheObserverAndTheGpInputThatRan) {
  WriteTorqueLog("train", TorqueHolds(3), 5.0);
  ASSERT_EQ(LearnPsi("data", "--model=" + kSoftArm + " --log=" + Path("train_log.csv") +
                                 " --gamma0=2 --eps=3e-3 --filter=0.5 --dwell=2 --gp_input=u --restarts=1")
                .exit_code,
            0);
  const CommandResult r = Estimate("learned", "--model=" + kSoftArm + " --log=" + Path("train_log.csv") +
                                                  " --observer=learned --gamma0=2 --gp=" + Path("data/gp.yaml") +
                                                  " --plots=false --report=true");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = ReadJson(Path("learned/summary.json"));
  EXPECT_EQ(j["gp_input"], "u");
  EXPECT_EQ(j["observer_description"], "learned (eq. 14): constant gamma0 = 2.000000 + Psi_hat (GP correction on u)");
  std::ifstream html(Path("learned/report.html"));
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("u (from the GP file"), std::string::npos);
}

// The pressure arm (softdob_twin, Pa): the tolerance from the data is 1e-3 of the range,
// tens of Pa, and finds the same holds as the old 1 Pa (catches a fraction so large that it
// merges pressure holds, or so small that the twin's holds split).
TEST_F(FirstDayTest, PressureArmDefaultsFindTheSameHolds) {
  const CommandResult twin = RunCommand(std::string(SOFTDOB_TWIN_BIN) +
                                            " --experiments=held_out --held_out_holds=3 "
                                            "--hold_time=6 --threads=1 --out=" + Path("twin"),
                                        dir_);
  ASSERT_EQ(twin.exit_code, 0) << twin.err;
  const std::string log = Path("twin/held_out_log.csv");
  ASSERT_TRUE(fs::exists(log)) << "softdob_twin's held-out log moved";
  const std::string model = Path("twin/model.yaml");
  const std::string args = "--model=" + model + " --log=" + log + " --calibration_log=" + log +
                           " --observer=constant --gamma0=2 --calibration_motion=false --localise=false";
  const CommandResult a = Estimate("data", args);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CommandResult b = Estimate("pa", args + " --calibration_u_tolerance=1");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const nlohmann::json ca = ReadJson(Path("data/summary.json"))["detection"]["calibration"];
  const nlohmann::json cb = ReadJson(Path("pa/summary.json"))["detection"]["calibration"];
  EXPECT_EQ(ca["hold_windows"], cb["hold_windows"]);
  EXPECT_GE(ca["hold_windows"].get<int>(), 3);
  EXPECT_GT(ca["u_tolerance"].get<double>(), 10.0);  // Pa: tens of Pa, not 1e-4
  EXPECT_LT(ca["u_tolerance"].get<double>(), 200.0);
  const CommandResult learn = LearnPsi("psi", "--model=" + model + " --log=" + log +
                                                  " --gamma0=0.5 --eps=3e-3 --filter=0.5 --dwell=2 --restarts=1");
  // Exit 0 (softdob_learn_psi: 2 bad input, 3 the hyperparameter fit failed, 4 fewer than
  // 2 steady states, nothing written): catches a tolerance that merges the twin's holds
  // into too few steady states (4) and a GP fit on them that fails (3, which still writes
  // summary.json, with fit_success false: the old != 2 passed it).
  ASSERT_EQ(learn.exit_code, 0) << learn.err;
  const nlohmann::json j = ReadJson(Path("psi/summary.json"));
  EXPECT_EQ(j["fit_success"], true);
  EXPECT_DOUBLE_EQ(j["u_tolerance"].get<double>(), ca["u_tolerance"].get<double>());
}

// --point repeated and --point=all: the columns per point (names in estimator_io.h), each
// the same as a single-point run's (catches points swapped, or every block mapped at the
// first point), and the single-point columns unchanged (the goldens pin them).
TEST_F(FirstDayTest, RepeatedPointsGiveAColumnBlockEach) {
  const std::string base = "--model=" + kGolden + "/model.yaml --log=" + kGolden +
                           "/table.csv --observer=constant --gamma0=2";
  ASSERT_EQ(Estimate("two", base + " --point=2:0.5 --point=3:1").exit_code, 0);
  ASSERT_EQ(Estimate("comma", base + " --point=2:0.5,3:1").exit_code, 0);
  ASSERT_EQ(Estimate("one", base + " --point=3:1").exit_code, 0);
  ASSERT_EQ(Estimate("all", base + " --point=all").exit_code, 0);
  ASSERT_EQ(Estimate("tips", base).exit_code, 0);
  const CsvTable two = ReadCsv(Path("two/estimate.csv")), one = ReadCsv(Path("one/estimate.csv"));
  const CsvTable comma = ReadCsv(Path("comma/estimate.csv"));
  const CsvTable all = ReadCsv(Path("all/estimate.csv")), tips = ReadCsv(Path("tips/estimate.csv"));
  EXPECT_EQ(one.ColumnIndex("point1_f_hat0"), -1);
  ASSERT_GE(one.ColumnIndex("f_hat0"), 0);
  EXPECT_EQ(two.columns, comma.columns);
  EXPECT_EQ((two.Columns("point2_f_hat") - one.Columns("f_hat")).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((two.Columns("point1_f_hat") - one.Columns("f_hat")).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(all.columns, tips.columns);
  EXPECT_EQ((all.Columns("tip3_f_hat") - one.Columns("f_hat")).cwiseAbs().maxCoeff(), 0.0);
  const nlohmann::json points = ReadJson(Path("two/summary.json"))["points"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0]["segment"], 2);
  EXPECT_EQ(points[0]["column_prefix"], "point1_");
  EXPECT_EQ(points[1]["column_prefix"], "point2_");
  // A bad entry in the list names the flag.
  const CommandResult bad = Estimate("bad", base + " --point=2:0.5 --point=4:1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--point"), std::string::npos) << bad.err;
}

// The per-contact table against a hand-checked twin log: the golden pole log (3 pole
// contacts; t_on / t_off from its f_ext above 0.01 N, segment 1 at s = z / (L0 + dL) of
// p_ext, written into pole_contacts.csv by hand) and the learned_pole configuration with
// the noise-only localisation. Detection by hand (events 1-3: t_start 0.71, 6.81, 13.01;
// t_detect 0.91, 7.01, 13.21; t_end 6.72, 12.95, 13.99): delays 0.28, 0.29, 0.39 s,
// duration errors 3.99, 4.12, 0 s. Each event's contact load is averaged over its plateau
// [t_start + 0.5 D, t_start + 0.9 D], D = t_peak - t_start (t_peak 2.74, 8.81, 13.99): by
// hand [1.725, 2.537], [7.81, 8.61], [13.5, 13.892] (catches another window, the event's end
// for its peak, or other fractions). The localisation
// columns are then recomputed here from events.csv and the inputs, the protocol's
// definitions (evaluation.h) applied by hand: segment right = the event's segment is the
// contact's; arc error = |(segment - 1 + s) - (1 - 1 + s_true)|; the truth force = the mean
// of pole.csv's f_ext over the event's plateau, scored when its norm is >= 0.05 N
// (--min_true_force), with ratio |f| / |f_true| and cosine f . f_true / (|f| |f_true|)
// (catches the truth at t_peak instead of the plateau, the inverse ratio, columns wired to
// the wrong field, a zero truth force scored). Events 1 and 2 outlast their contacts by
// ~4 s, but their statistic peaks at the release (2.73, 8.83), so every plateau lies inside
// its contact and every force is scored.
TEST_F(FirstDayTest, ContactTableMatchesTheHandCheckedPoleLog) {
  const CommandResult r = Estimate(
      "pole", "--model=" + kGolden + "/model.yaml --log=" + kGolden + "/pole.csv --observer=learned "
              "--gamma0=0.5 --gp=" + kGolden + "/gp.yaml --gp_input=u --point=3:1 --calibration_log=" +
              kGolden + "/cal.csv --calibration_motion=false --detector=threshold --contacts=" + kGolden + "/pole_contacts.csv" +
              " --localise_covariance=noise");  // the default, spelled out
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable t = ReadCsv(Path("pole/contacts.csv"));
  EXPECT_EQ(t.columns, ContactScoreColumns());
  ASSERT_EQ(t.rows(), 3);
  const CsvTable events = ReadCsv(Path("pole/events.csv"));
  ASSERT_EQ(events.rows(), 3);
  const std::vector<TrueContact> truth = ReadContacts(kGolden + "/pole_contacts.csv");
  ASSERT_EQ(truth.size(), 3u);
  const CsvTable pole = ReadCsv(kGolden + "/pole.csv");
  const Eigen::VectorXd t_log = pole.Column("t");
  const Eigen::MatrixXd f_ext = pole.Columns("f_ext");
  ASSERT_EQ(f_ext.cols(), 3);
  const double delay[3] = {0.28, 0.29, 0.39}, duration[3] = {3.99, 4.12, 0.0};
  const double plateau_from[3] = {1.725, 7.81, 13.5}, plateau_to[3] = {2.537, 8.61, 13.892};
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("contact " + std::to_string(i + 1));
    auto cell = [&](const char* c) { return t.data(i, t.ColumnIndex(c)); };
    auto ev = [&](const char* c) { return events.Column(c)[i]; };
    EXPECT_EQ(cell("status"), 0);  // detected
    EXPECT_EQ(cell("event"), i + 1);  // catches a 0-based event id
    EXPECT_NEAR(cell("delay"), delay[i], 1e-9);  // catches t_start for t_detect
    EXPECT_NEAR(cell("duration_error"), duration[i], 1e-9);
    // The plateau: 1e-9 s is the rounding of t_start + fraction D (the times are on a 0.01 s grid).
    EXPECT_NEAR(ev("t_plateau_from"), plateau_from[i], 1e-9);
    EXPECT_NEAR(ev("t_plateau_to"), plateau_to[i], 1e-9);
    EXPECT_EQ(cell("localised"), 1);
    EXPECT_EQ(cell("segment_right"), ev("segment") == truth[i].segment ? 1 : 0);
    // 1e-12: one subtraction of numbers of order 1 printed with 17 digits.
    EXPECT_NEAR(cell("arc_error"),
                std::abs((ev("segment") - 1 + ev("s")) - (truth[i].segment - 1 + truth[i].s)), 1e-12);
    Eigen::Vector3d f_true = Eigen::Vector3d::Zero();
    int n = 0;
    for (Eigen::Index k = 0; k < t_log.size(); ++k) {
      if (t_log[k] < ev("t_plateau_from") || t_log[k] > ev("t_plateau_to")) continue;
      f_true += f_ext.row(k).transpose();
      ++n;
    }
    ASSERT_GT(n, 0);
    f_true /= n;
    const bool scored = f_true.norm() >= 0.05;
    EXPECT_EQ(cell("force_scored"), scored ? 1 : 0) << "|f_true| " << f_true.norm();
    if (!scored) continue;
    const Eigen::Vector3d f(ev("f0"), ev("f1"), ev("f2"));
    // 1e-9 relative: a mean over ~40 samples and one quotient, against the CSV's 17 digits.
    const double ratio = f.norm() / f_true.norm(), cosine = f.dot(f_true) / (f.norm() * f_true.norm());
    EXPECT_NEAR(cell("force_ratio"), ratio, 1e-9 * ratio);
    EXPECT_NEAR(cell("direction_cosine"), cosine, 1e-9);
  }
  // Every plateau lies inside its contact (the truth there is ~12 N).
  for (int i = 0; i < 3; ++i) EXPECT_EQ(t.data(i, t.ColumnIndex("force_scored")), 1) << "contact " << i + 1;
  // summary.json: the same, by name, and the protocol's counts.
  const nlohmann::json c = ReadJson(Path("pole/summary.json"))["contacts"];
  EXPECT_EQ(c["detected"], 3);
  EXPECT_EQ(c["false_events"], 0);
  EXPECT_NEAR(c["median_delay_s"].get<double>(), 0.29, 1e-9);
  EXPECT_EQ(c["per_contact"][2]["status"], "detected");
  EXPECT_EQ(c["per_contact"][2]["kind"], "pole");
  EXPECT_EQ(c["per_contact"][0]["force_scored"], true);
  // One implementation: the protocol's EvaluateEvents on the files written gives the table.
  const Evaluation e = EvaluateEvents(ReadContacts(kGolden + "/pole_contacts.csv"),
                                      ReadEvents(Path("pole/events.csv")), t_log, f_ext);
  EXPECT_EQ((ContactScoreTable(ReadContacts(kGolden + "/pole_contacts.csv"), ReadEvents(Path("pole/events.csv")), e) -
             t.data).cwiseAbs().maxCoeff(), 0.0);
}

// The localisation's statistic normalised by the predicted covariance (issue 22): with
// kPredicted each event's contact load is weighed with its own noise (the plateau's and the
// baseline's) plus the non-noise part of the detector's covariance at the peak,
// Sigma(t_peak) - gamma W / 2 (catches the noise-only covariance left in, the load's noise
// dropped, or the peak's noise part counted twice); the best point's chi2 is
// ||L^-1 (Jc(q)^T f - tau)||^2 under that covariance at the plateau's mean posture q and
// load tau (catches a statistic on another scale, or the peak's posture and ContactTau);
// LocalisedEvent::predicted reports the same statistic; and that statistic is on the
// chi-square scale its p-value assumes: pooled over the 3 events (sum of chi2 against
// chi-square with the summed dof) neither far in the upper tail (a covariance too small:
// the model error left out) nor the lower (one too large). Measured: chi2 4.04, 9.74, 4.48
// on dof 6, 5, 5 (pooled 18.3 on 16, p 0.31); the noise-only chi2 7.16, 11.8, 6.28 (pooled
// 25.2, p 0.07) are larger on every event.
TEST(Localisation, ChiSquareIsNormalisedByThePredictedCovariance) {
  const Model model = ReadModelFile(kGolden + "/model.yaml");
  const MotionLog log = ReadMotionLog(kGolden + "/pole.csv", model.nq(), model.nu());
  auto run = [&](LocalisationCovariance kind) {
    EstimatorOptions o;
    o.observer = ObserverKind::kConstant;
    o.gamma0 = 2.0;
    o.covariance = ReadCovarianceFile(kGolden + "/expected/learned_pole/covariance.json", model.nq());
    o.detector.method = DetectionMethod::kThreshold;  // the three hand-checked events
    o.localisation_covariance = kind;
    auto est = std::make_unique<Estimator>(model, o);
    for (int k = 0; k < log.rows(); ++k) est->Update(log.t[k], log.q.row(k).transpose(), log.u.row(k).transpose());
    est->Finish();
    return est;
  };
  const auto predicted = run(LocalisationCovariance::kPredicted);
  const auto noise = run(LocalisationCovariance::kNoise);
  ASSERT_EQ(predicted->events().size(), 3u);
  ASSERT_EQ(noise->events().size(), 3u);
  const TauCovarianceModel& m = *predicted->options().covariance;
  double chi2_sum = 0.0;
  int dof_sum = 0;
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("event " + std::to_string(i + 1));
    const LocalisedEvent& le = predicted->events()[i];
    ASSERT_TRUE(le.localised);
    const Eigen::MatrixXd expected =
        le.load.noise_cov + le.event.peak_cov - 0.5 * m.gamma * m.noise_intensity;
    // The same three-term sum: equal to its rounding (measured 0).
    EXPECT_LT((le.contact_cov - expected).norm(), 1e-12 * expected.norm());
    // The peak's non-noise part is there (the model error of learned_pole's calibration):
    // the covariance exceeds the load's noise by more than rounding.
    EXPECT_GT((le.contact_cov - le.load.noise_cov).trace(), 0.1 * le.load.noise_cov.trace());
    // The best point's chi2 recomputed under that covariance, at the plateau's posture and
    // load. 1e-9 relative: the same residual by another route (CalcNees solves with the
    // covariance, the inference whitens with its Cholesky factor), rounding only.
    const ContactCandidate& b = le.localisation.best;
    Kinematics kin;
    CalcKinematics(model, le.load.q, &kin);
    Eigen::Matrix3Xd jv(3, model.nq());
    CalcBodyPoint(model, le.load.q, kin, b.segment, b.s, &jv);
    const Eigen::VectorXd r = jv.transpose() * b.force - le.load.tau;
    EXPECT_NEAR(b.chi2, CalcNees(r, le.contact_cov), 1e-9 * (1 + b.chi2));
    // The same statistic reported beside it (Score's recomputation: rounding, 1e-9).
    EXPECT_NEAR(le.predicted.chi2, b.chi2, 1e-9 * b.chi2);
    // The predicted covariance contains the noise one: a smaller chi2 than noise-only.
    EXPECT_LT(b.chi2, noise->events()[i].localisation.best.chi2);
    chi2_sum += le.predicted.chi2;
    dof_sum += le.predicted.dof;
  }
  // Pooled: within the central 98 % of chi-square(dof_sum) (dof_sum 16 here: [5.8, 32]).
  ASSERT_GT(dof_sum, 0);
  const double p_pooled = ChiSquareSurvival(chi2_sum, dof_sum);
  EXPECT_GT(p_pooled, 0.01) << "pooled chi2 " << chi2_sum << " on " << dof_sum;
  EXPECT_LT(p_pooled, 0.99) << "pooled chi2 " << chi2_sum << " on " << dof_sum;
}

// Without a contacts file the contacts come from the log's own truth (f_ext, p_ext: the
// pressure twin writes no contacts.csv): on the pole log they are the hand-checked ones
// (catches a wrong threshold or merge: other times; the nearest-point search: another
// segment or s), and the table is the same as with the file up to s (0.50/0.50/0.49 by
// hand from z / (L0 + dL), here the nearest of 101 grid points).
TEST_F(FirstDayTest, ContactsFromTheLogsTruthAreTheHandCheckedOnes) {
  const CommandResult r = Estimate(
      "pole", "--model=" + kGolden + "/model.yaml --log=" + kGolden + "/pole.csv --observer=learned "
              "--gamma0=0.5 --gp=" + kGolden + "/gp.yaml --gp_input=u --point=3:1 --calibration_log=" +
              kGolden + "/cal.csv --calibration_motion=false --detector=threshold");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable t = ReadCsv(Path("pole/contacts.csv"));
  const std::vector<TrueContact> hand = ReadContacts(kGolden + "/pole_contacts.csv");
  ASSERT_EQ(t.rows(), 3);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("contact " + std::to_string(i + 1));
    EXPECT_EQ(t.data(i, t.ColumnIndex("t_on")), hand[i].t_on);
    EXPECT_EQ(t.data(i, t.ColumnIndex("t_off")), hand[i].t_off);
    EXPECT_EQ(t.data(i, t.ColumnIndex("segment")), 1);
    EXPECT_NEAR(t.data(i, t.ColumnIndex("s")), hand[i].s, 0.03);
    EXPECT_NEAR(t.data(i, t.ColumnIndex("f_true_norm")), hand[i].force.norm(), 1e-9);
    EXPECT_EQ(t.data(i, t.ColumnIndex("kind")), -1);  // "log": not a twin's kind
    EXPECT_EQ(t.data(i, t.ColumnIndex("status")), 0);
  }
  const nlohmann::json c = ReadJson(Path("pole/summary.json"))["contacts"];
  EXPECT_EQ(c["per_contact"][0]["kind"], "log");
  EXPECT_NE(c["file"].get<std::string>().find("(f_ext, p_ext)"), std::string::npos);
}

// ContactScoreTable's columns on a case with a wrong segment, a masked and a missed contact
// (catches columns wired to the wrong EventMatch field).
TEST(ContactScoreTable, WrongSegmentMaskedAndMissed) {
  std::vector<TrueContact> contacts(3);
  contacts[0] = {1.0, 2.0, 2, 0.5, Eigen::Vector3d(1, 0, 0), "push"};
  contacts[1] = {2.5, 3.0, 1, 0.5, Eigen::Vector3d(1, 0, 0), "push"};  // inside event 1's span
  contacts[2] = {8.0, 9.0, 3, 0.5, Eigen::Vector3d(0, 1, 0), "pole"};
  ScoredEvent e;
  e.event = 7;
  e.t_start = 1.1, e.t_detect = 1.3, e.t_end = 4.0, e.t_peak = 1.5;
  e.localised = true, e.segment = 3, e.s = 0.25, e.force = Eigen::Vector3d(2, 0, 0);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(101, 0.0, 10.0);
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(101, 3);
  for (int k = 10; k <= 20; ++k) f(k, 0) = 1.0;
  const Evaluation ev = EvaluateEvents(contacts, {e}, t, f);
  const Eigen::MatrixXd table = ContactScoreTable(contacts, {e}, ev);
  const std::vector<std::string> cols = ContactScoreColumns();
  auto at = [&](int r, const std::string& c) {
    return table(r, std::find(cols.begin(), cols.end(), c) - cols.begin());
  };
  EXPECT_EQ(at(0, "status"), 0);
  EXPECT_EQ(at(0, "event"), 7);  // events.csv's id, not the index
  EXPECT_NEAR(at(0, "delay"), 0.3, 1e-12);
  EXPECT_EQ(at(0, "segment_right"), 0);
  EXPECT_NEAR(at(0, "arc_error"), 2.25 - 1.5, 1e-12);
  EXPECT_NEAR(at(0, "force_ratio"), 2.0, 1e-12);
  EXPECT_EQ(at(1, "status"), 1);  // masked by event 7
  EXPECT_EQ(at(1, "event"), 7);
  EXPECT_EQ(at(2, "status"), 2);
  EXPECT_EQ(at(2, "event"), 0);
  EXPECT_EQ(at(2, "kind"), 1);
}

}  // namespace
}  // namespace softdob
