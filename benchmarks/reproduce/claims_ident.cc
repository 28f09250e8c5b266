// Issue 21's claims, identification for arms where inertia matters:
//  - ident.se_calibration.soft_arm: seeded repeats of the soft MuJoCo arm's identification
//    log, the median over parameters of (spread of the estimates over the repeats) /
//    (the reported standard error) (benchmarks/identification/se_calibration.h);
//  - ident.full_dynamics_cost_ratio.<arm>: CPU time of the full-dynamics fit over the
//    model (2) fit of the same log (benchmarks/identification/cost_ratio.h, as
//    identification_benchmark's BM_FullDynamicsCostRatio).
// All jobs (the two cost cases first, the longest, then the repeats) share one pool of
// ctx.threads threads; the cost ratio is CPU time of the job's own thread.

#include <string>
#include <vector>

#include "benchmarks/identification/cost_ratio.h"
#include "benchmarks/identification/se_calibration.h"
#include "benchmarks/reproduce/claim_util.h"
#include "benchmarks/reproduce/claims.h"

namespace softdob::reproduce {
namespace {

const std::string kSoftArm = std::string(SOFTDOB_SOURCE_DIR) + "/data/models/soft_arm.yaml";

// The repeats (se_calibration.h): the protocol's holds run, every hold drawn afresh per
// repeat (seed 1000 + r) as well as the mocap noise (seed r), so that each repeat is a new
// log, and every window of it a new draw, which is what the sandwich's groups assume. Full:
// 16 repeats of 9 holds of 12 s (the training run's count and length); quick: 6 of 5.
se_calibration::Options SeOptions(const Context& ctx) {
  se_calibration::Options o;
  o.model_file = kSoftArm;
  o.repeats = ctx.quick ? 6 : 16;
  o.run = "holds";
  o.random_holds = ctx.quick ? 5 : 9;
  o.reseed_inputs = true;
  return o;
}

// Paper arm: 20 steps (60 s) full, 5 (15 s) quick; soft arm: the training run's 9 holds
// (116 s) full, its first 2 (32 s: the sag from straight, one input change) quick.
cost_ratio::Case MakeCostCase(int k, bool quick) {
  if (k == 0) return cost_ratio::SoftArmCase(kSoftArm, quick ? 2 : 9);
  return cost_ratio::PaperArmCase(cost_ratio::PaperArmStepLog(quick ? 5 : 20));
}

Claim CostClaim(const cost_ratio::Case& c, const cost_ratio::Measurement& m) {
  const StageReport& st = m.full.stages.back();
  std::string damping;
  for (int i = 0; i < m.full.model.nq(); ++i) {
    damping += (i ? " " : "") + Fmt(m.full.model.damping(i, i));
  }
  Claim claim;
  claim.id = "ident.full_dynamics_cost_ratio." + c.arm;
  claim.paper = "(issue 21: <= 10x the model (2) fit of the same log)";
  claim.value = m.ratio();
  claim.unit = "1";
  claim.note = "CPU time of the calling thread (one thread per fit): full-dynamics fit " +
               Fmt(m.full_cpu_s) + " s (" + st.integrator + ", " + std::to_string(st.substeps) +
               " steps per sample, " + std::to_string(st.iterations) + " iterations, " +
               std::to_string(st.rejected_steps) + " rejected) over model (2) fit " +
               Fmt(m.model2_cpu_s) + " s (" +
               std::to_string(m.model2.stages.back().iterations) + " iterations, " +
               std::to_string(m.model2.stages.back().rejected_steps) +
               " rejected), statics + damping, " +
               "log " + Fmt(c.log.t[c.log.t.size() - 1] - c.log.t[0]) + " s at 100 Hz (" +
               c.log.name + "); full-model dampings [N s/m]: " + damping +
               ". Machine-dependent (the two fits stress cache and vector units differently).";
  return claim;
}

Claim SeClaim(const se_calibration::Options& o, const se_calibration::Result& r) {
  std::string rows;
  for (const auto& row : r.rows) {
    rows += " " + row.name.substr(0, row.name.find(' ')) + " " + Fmt(row.spread / row.sandwich) +
            "/" + Fmt(row.spread / row.classic) + ";";
  }
  Claim c;
  c.id = "ident.se_calibration.soft_arm";
  c.paper = "(issue 21: spread of the estimates across seeded repeats of the log within "
            "[0.5, 2] x the reported standard error, median over parameters)";
  c.value = r.median_sandwich;
  c.unit = "1";
  c.note = std::to_string(o.repeats) + " repeats r of the protocol's holds run (" +
           std::to_string(o.random_holds) +
           " random holds of 12 s, seed 1000 + r; mocap noise seed r), model (2), rest threshold 2 mm; "
           "value: median over " + std::to_string(r.sandwich_count) +
           " parameters of spread / mean sandwich SE (a spread of R repeats is uncertain by "
           "~1/sqrt(2(R-1)) = " + Fmt(1.0 / std::sqrt(2.0 * (o.repeats - 1))) +
           "); classic SE: median " + Fmt(r.median_classic) +
           ". Per parameter spread/sandwich / spread/classic:" + rows;
  return c;
}

std::vector<Claim> IdentClaims(const Context& ctx) {
  const se_calibration::Options so = SeOptions(ctx);
  const se_calibration::Experiment experiment(so);
  std::vector<cost_ratio::Case> cases(2);
  std::vector<cost_ratio::Measurement> cost(2);
  std::vector<IdentificationResult> fits(so.repeats);
  ParallelFor(2 + so.repeats, ctx.threads, [&](int k) {
    if (k < 2) {
      cases[k] = MakeCostCase(k, ctx.quick);
      cost[k] = cost_ratio::Measure(cases[k]);
    } else {
      fits[k - 2] = experiment.Fit(k - 2);
    }
  });
  std::vector<Claim> claims;
  claims.push_back(CostClaim(cases[1], cost[1]));
  claims.push_back(CostClaim(cases[0], cost[0]));
  claims.push_back(SeClaim(so, experiment.Summarise(fits)));
  return claims;
}

}  // namespace

SOFTDOB_REGISTER_CLAIMS(ident, IdentClaims);

}  // namespace softdob::reproduce
