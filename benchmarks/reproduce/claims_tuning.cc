// Issue 7's claims: the gain schedule tuned with NLopt (estimation/tuning.h) on one seeded
// scenario set and evaluated on a different, held-out seeded set against the paper's
// hand-picked eq. (12) gains (gamma0 = 10, p = 10, w = 10).

#include <cmath>
#include <filesystem>
#include <sstream>

#include "benchmarks/reproduce/claim_util.h"
#include "benchmarks/reproduce/claims.h"
#include "estimation/gains_io.h"
#include "estimation/internal/tuning.h"
#include "problems/scenarios.h"

namespace softdob::reproduce {
namespace {

std::vector<TuningCase> Cases(const std::string& spec, uint64_t seed, const Context& ctx) {
  ScenarioSetOptions o;
  o.entries = ParseScenarioSpec(spec);
  o.seed = seed;
  o.q_noise_std = 1e-4;  // 0.1 mm, motion-capture-like
  std::vector<std::string> failures;
  return SimulateCases(MakeTuningScenarios(MakePaperSimulationModel(), o), ctx.threads,
                       &failures);
}

std::vector<Claim> TuningClaims(const Context& ctx) {
  // Budget: ~2 min on 2 cores for the full run, ~20 s with --quick.
  const std::string train_spec = ctx.quick ? "sim1:1,steps:2" : "sim1:2,sim2:1,steps:3";
  const std::string held_spec = ctx.quick ? "sim1:1,sim2:1,steps:2" : "sim1:2,sim2:2,steps:4";
  const int evals = ctx.quick ? 30 : 120;
  ObjectiveConfig config;
  config.threads = ctx.threads;
  // Compare at equal steady-state accuracy: with 0.1 mm noise on q the steady-state RMS
  // error grows with the steady-state gamma, so any difference from the paper's is charged.
  config.match_steady_state = true;
  const GainScheduleParams paper = PaperGains();
  TuningObjective train(Cases(train_spec, ctx.seed, ctx), config, paper);
  GainScheduleParams base = paper;
  base.dynamic_force = true;
  base.quiet_input = true;
  base.motion_boost = true;
  GainScheduleParams start = base;
  start.force_scale = 10.0;  // neutral: g_dyn ~ 1
  start.raise = 0.01;        // neutral: g_quiet ~ 1
  start.boost = 0.01;        // neutral: g_move ~ 1
  TunerOptions topt;
  topt.max_evaluations = evals;
  topt.max_seconds = ctx.quick ? 12.0 : 100.0;
  topt.seed = ctx.seed;
  const std::string out = ctx.out.empty() ? "" : (std::filesystem::path(ctx.out) / "tune").string();
  const TuneResult r = TuneGains(train, DefaultGainSpace(base), start, topt, out);

  TuningObjective held(Cases(held_spec, ctx.seed + 1000, ctx), config, paper);
  const ObjectiveValue tuned = held.Evaluate(r.best);
  const ObjectiveValue& ref = held.reference();
  const double ratio = tuned.transient_error / ref.transient_error;

  std::vector<Claim> claims;
  Claim c;
  c.id = "tune.transient_error_ratio";
  c.paper = "Sec. III-B: gamma0 = 10, p = 10, w = 10 picked by hand; two schedules named, "
            "not tried (softdob: >= 30 % lower transient error at equal steady-state accuracy)";
  c.value = ratio;
  c.unit = "1";
  std::ostringstream n;
  n << "held-out set " << held_spec << " (seed " << ctx.seed + 1000 << ", q noise 0.1 mm, "
    << held.cases().size() << " cases): int ||tau_hat - tau_ext|| dt tuned "
    << Fmt(tuned.transient_error) << " N s vs paper " << Fmt(ref.transient_error)
    << " N s; steady-state RMS max tuned " << Fmt(tuned.steady_state_rms_max) << " N vs paper "
    << Fmt(ref.steady_state_rms_max) << " N; held-out objective " << Fmt(tuned.value)
    << " vs " << Fmt(ref.value) << ". Tuned on " << train_spec << " (seed " << ctx.seed
    << "): objective " << Fmt(r.before.value) << " -> " << Fmt(r.after.value) << " in "
    << r.search.evaluations << " evaluations, " << Fmt(r.search.seconds) << " s. "
    << r.best.Describe();
  c.note = n.str();
  claims.push_back(c);

  Claim f;
  f.id = "tune.false_alarms";
  f.paper = "(not in the paper) false contact detections before contact, ||tau_hat||_inf > "
            "0.05 N";
  f.value = tuned.false_alarms;
  f.unit = "count";
  f.note = "held-out set, tuned gains (episodes over " + std::to_string(held.cases().size()) +
           " cases); paper gains: " + std::to_string(ref.false_alarms) +
           "; mean detection delay tuned " + Fmt(tuned.detection_delay_mean) + " s vs paper " +
           Fmt(ref.detection_delay_mean) + " s";
  claims.push_back(f);
  return claims;
}

}  // namespace

SOFTDOB_REGISTER_CLAIMS(tuning, TuningClaims);

}  // namespace softdob::reproduce
