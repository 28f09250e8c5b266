// Bad input to the tuning library (estimation/internal/tuning.h) and the twin's protocol
// (estimation/twin_scenarios.h) throws InputError naming the field, where it used to abort
// on a CHECK: a model that fails ValidateModel, an invalid objective config, an empty case
// set, a bad input unit or gain space, and pressures at which the twin has no usable
// static equilibrium.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "estimation/gain_schedule.h"
#include "estimation/internal/tuning.h"
#include "estimation/twin_scenarios.h"
#include "problems/errors.h"
#include "problems/scenarios.h"
#include "problems/twin.h"

namespace softdob {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Runs f, expecting an InputError whose field is `field` and whose what() contains
// `message` (the field is part of what(): "FIELD: MESSAGE").
template <typename F>
void ExpectInputError(F f, const std::string& field, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected field '" << field << "')";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(field + ": "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

ScenarioSetOptions OneCase() {
  ScenarioSetOptions o;
  o.entries = {{"sim1", 1}};
  o.duration = 20.0;
  return o;
}

TEST(TuningInputErrors, InvalidModelNamesTheModelAndItsField) {
  Model model = MakePaperSimulationModel();
  model.segments[1].mass = -1.0;
  ExpectInputError([&] { MakeTuningScenarios(model, OneCase()); }, "model",
                   "segments[1].mass");
}

TEST(TuningInputErrors, InvalidObjectiveConfigNamesTheMember) {
  const Model model = MakePaperSimulationModel();
  ObjectiveConfig config;
  config.detection_threshold = -0.1;
  // The config is checked before the cases: an empty set is enough.
  ExpectInputError([&] { TuningObjective(std::vector<TuningCase>{}, config, PaperGains()); },
                   "objective config", "detection_threshold");
  config = ObjectiveConfig();
  config.threads = 0;
  ExpectInputError([&] { TuningObjective(std::vector<TuningCase>{}, config, PaperGains()); },
                   "objective config", "threads");
}

TEST(TuningInputErrors, EmptyCaseSet) {
  ExpectInputError(
      [&] { TuningObjective(std::vector<TuningCase>{}, ObjectiveConfig(), PaperGains()); },
      "cases", "no tuning cases");
}

TEST(TuningInputErrors, InputUnitMustBePositiveAndFinite) {
  for (double u_unit : {0.0, -1.0, kNaN, std::numeric_limits<double>::infinity()}) {
    ExpectInputError([&] { DefaultGainSpace(PaperGains(), u_unit); }, "u_unit",
                     "must be positive and finite");
  }
}

TEST(TuningInputErrors, GainSpaceBoundsAndNames) {
  const Model model = MakePaperSimulationModel();
  std::vector<std::string> failures;
  const std::vector<TuningCase> cases =
      SimulateCases(MakeTuningScenarios(model, OneCase()), 1, &failures);
  ASSERT_EQ(cases.size(), 1u);
  const TuningObjective objective(cases, ObjectiveConfig(), PaperGains());
  TunerOptions options;
  options.max_evaluations = 2;
  GainSpace space = DefaultGainSpace(PaperGains());
  space.dims[1].lower = 60.0;  // pole [60, 50]
  ExpectInputError([&] { TuneGains(objective, space, PaperGains(), options); },
                   "gain space pole", "0 < lower < upper < inf");
  space = DefaultGainSpace(PaperGains());
  space.dims[0].lower = 0.0;  // gamma0 [0, 100]: log10(0)
  ExpectInputError([&] { TuneGains(objective, space, PaperGains(), options); },
                   "gain space gamma0", "0 < lower < upper < inf");
  space = DefaultGainSpace(PaperGains());
  space.dims.push_back({"gamma1", 1.0, 2.0});
  ExpectInputError([&] { TuneGains(objective, space, PaperGains(), options); },
                   "gain space gamma1", "unknown gain parameter");
  space.dims.clear();
  ExpectInputError([&] { TuneGains(objective, space, PaperGains(), options); }, "gain space",
                   "no dimension");
}

TEST(TwinScenarioInputErrors, TablePressureWithoutDistinctPostures) {
  const Twin twin = MakeTwin(TwinOptions::Nominal());
  TwinProtocolOptions o;
  o.pressure = 0.0;  // 50 % and 75 % of nothing: one posture
  ExpectInputError([&] { MakeTableExperiment(twin, o); }, "pressure", "coincide");
}

// 1e15 Pa (a units slip; the solver still finds equilibria at 1e10 Pa) and NaN.
TEST(TwinScenarioInputErrors, PressuresWithoutEquilibrium) {
  const Twin twin = MakeTwin(TwinOptions::Nominal());
  for (double p : {1e15, kNaN}) {
    TwinProtocolOptions o;
    o.pressure = p;
    ExpectInputError([&] { MakeTableExperiment(twin, o); }, "pressure", "no static equilibrium");
    o = TwinProtocolOptions();
    o.pole_pressure = p;
    ExpectInputError([&] { MakePoleExperiment(twin, o, 0); }, "pole_pressure",
                     "no static equilibrium");
  }
}

}  // namespace
}  // namespace softdob
