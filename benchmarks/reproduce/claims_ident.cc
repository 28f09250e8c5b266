// Issue 21's claims, identification for arms where inertia matters:
//  - ident.se_calibration.soft_arm.*: seeded repeats of the soft MuJoCo arm's
//    identification log; per parameter (spread of the estimates over the repeats) / (the
//    mean reported standard error) (benchmarks/identification/se_calibration.h); per kind
//    (stiffness, damping) its median and the worst factor max(ratio, 1 / ratio), for the
//    sandwich SE (with goals) and the classic one (descriptive: it shows a too small SE);
//  - ident.full_dynamics_cost_ratio.<arm>: CPU time of the full-dynamics fit over the
//    model (2) fit of the same log (benchmarks/identification/cost_ratio.h, as
//    identification_benchmark's BM_FullDynamicsCostRatio).
// All jobs (the two cost cases first, the longest, then the repeats) share one pool of
// ctx.threads threads; the cost ratio is CPU time of the job's own thread.

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "benchmarks/identification/cost_ratio.h"
#include "benchmarks/identification/se_calibration.h"
#include "benchmarks/reproduce/claim_util.h"
#include "benchmarks/reproduce/claims.h"
#include "estimation/contact_detector.h"  // ChiSquareCdf

namespace softdob::reproduce {
namespace {

const std::string kSoftArm = std::string(SOFTDOB_SOURCE_DIR) + "/data/models/soft_arm.yaml";

// The repeats (se_calibration.h): the protocol's holds run, every hold drawn afresh per
// repeat as well as the mocap noise, so that each repeat is a new log, and every window of
// it a new draw, which is what the sandwich's groups assume. Full: 16 repeats of 9 holds of
// 12 s (the training run's count and length); quick: 6 of 5. Seeds: the identification
// evaluation range, offset 200 (inputs 1000 + 200 + r, noise 200 + r); offsets 0 (which
// chose the experiment) and 100 (looked at after) are tuning ranges (docs/evaluation.md).
se_calibration::Options SeOptions(const Context& ctx) {
  se_calibration::Options o;
  o.model_file = kSoftArm;
  o.repeats = ctx.quick ? 6 : 16;
  o.run = "holds";
  o.random_holds = ctx.quick ? 5 : 9;
  o.reseed_inputs = true;
  o.seed_offset = se_calibration::kEvaluationOffset;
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
  claim.paper = "(not in the paper)";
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

// The factor F with P(1/F <= s / sigma <= F) = 1 - level / count for the sample sd s of R
// normal draws ((R - 1) s^2 / sigma^2 ~ chi2(R - 1)): with an SE that is the estimates' sd,
// the worst factor of `count` parameters stays within F with probability >= 1 - level,
// whatever their correlation (Bonferroni). Count 6, level 0.05: 1.72 at R = 16, 3.12 at 6.
double CalibratedWorstFactor(int repeats, int count, double level) {
  const double nu = repeats - 1;
  auto cover = [&](double f) {
    return ChiSquareCdf(f * f * nu, repeats - 1) - ChiSquareCdf(nu / (f * f), repeats - 1);
  };
  double lo = 1, hi = 100;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cover(mid) < 1 - level / count ? lo : hi) = mid;
  }
  return hi;
}

// What every se_calibration claim's note says: the experiment, the sampling uncertainty
// and every parameter's two ratios.
std::string SeNote(const se_calibration::Options& o, const se_calibration::Result& r) {
  std::string rows;
  for (const auto& row : r.rows) {
    rows += " " + row.name.substr(0, row.name.find(' ')) + " " +
            Fmt(row.spread / row.sandwich) + "/" + Fmt(row.spread / row.classic) + ";";
  }
  const int first = o.seed_offset + 1, last = o.seed_offset + o.repeats;
  return std::to_string(o.repeats) + " repeats r of the protocol's holds run (" +
         std::to_string(o.random_holds) + " random holds of 12 s, seeds " +
         std::to_string(1000 + first) + ".." + std::to_string(1000 + last) +
         "; mocap noise seeds " + std::to_string(first) + ".." + std::to_string(last) +
         ", the identification evaluation range), model (2), rest threshold 2 mm; a spread "
         "of R repeats is uncertain by ~1/sqrt(2(R-1)) = " +
         Fmt(1.0 / std::sqrt(2.0 * (o.repeats - 1))) + "; a calibrated SE's worst of 6 stays "
         "within a factor " + Fmt(CalibratedWorstFactor(o.repeats, 6, 0.05)) +
         " either way with 95 % (chi2(R-1)). Over all 12: median spread / sandwich " +
         Fmt(r.median_sandwich) + ", / classic " + Fmt(r.median_classic) +
         ". Per parameter spread/sandwich / spread/classic:" + rows;
}

// The claims, each a kind, an SE and a statistic: `_median` (median over the kind's
// parameters of spread / SE) or `_worst` (the largest max(ratio, 1 / ratio)). No stiffness
// median: on the tuning ranges both SEs' lie in [0.5, 2] (sandwich 0.98, 1.11; classic
// 0.71, 0.65), so it could not tell them apart; the worst does (1.12, 1.41 against 4.8, 3.6).
struct SeSpec {
  const char* id;    // after "ident.se_calibration.soft_arm."
  const char* kind;  // "damping." or "stiffness."
  bool sandwich, worst;
  const char* paper;
};

const SeSpec kSeSpecs[] = {
    {"damping_median", "damping.", true, false,
     "(not in the paper: spread across seeded repeats of the log within [0.5, 2] x the reported "
     "standard error; sandwich SE, median over the 6 dampings)"},
    {"damping_worst", "damping.", true, true,
     "(the worst of the 6 dampings' max(spread / SE, SE / spread), sandwich SE, within the "
     "factor a calibrated SE keeps with 95 % at R = 16: 1.725)"},
    {"stiffness_worst", "stiffness.", true, true,
     "(the worst of the 6 stiffnesses' max(spread / SE, SE / spread), sandwich SE, within "
     "1.725 as for the dampings)"},
    {"classic_damping_median", "damping.", false, false,
     "(descriptive: the classic SE's median spread / SE over the 6 dampings)"},
    {"classic_damping_worst", "damping.", false, true,
     "(descriptive: the classic SE's worst max(spread / SE, SE / spread) over the 6 dampings)"},
};

std::vector<Claim> SeClaims(const se_calibration::Options& o, const se_calibration::Result& r) {
  const std::string note = SeNote(o, r);
  std::vector<Claim> claims;
  for (const SeSpec& spec : kSeSpecs) {
    const se_calibration::KindSummary k =
        se_calibration::SummariseKind(r, spec.kind, spec.sandwich);
    Claim c;
    c.id = std::string("ident.se_calibration.soft_arm.") + spec.id;
    c.paper = spec.paper;
    c.value = spec.worst ? k.worst : k.median;
    c.unit = "1";
    c.note = std::string(spec.sandwich ? "sandwich" : "classic") + " SE over " +
             std::to_string(k.count) + " " + spec.kind + "*: median " + Fmt(k.median) +
             ", worst " + k.worst_name + " (spread / SE " + Fmt(k.worst_ratio) + ", the SE " +
             (k.worst_ratio > 1 ? "too small" : "too large") + "). " + note;
    claims.push_back(c);
  }
  return claims;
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
  for (Claim& c : SeClaims(so, experiment.Summarise(fits))) claims.push_back(std::move(c));
  return claims;
}

}  // namespace

SOFTDOB_REGISTER_CLAIMS(ident, IdentClaims);

}  // namespace softdob::reproduce
