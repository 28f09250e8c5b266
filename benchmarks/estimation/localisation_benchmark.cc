// Cost of localising one contact, side by side on the same inputs: InferContact (the grid
// posterior, estimation/contact_inference.h, default options: 40 cells per segment and the
// golden-section refinement) and the older ContactLocaliser::Localise (Ceres from 3 starts
// per segment, estimation/localisation.h, default options), on the paper's arm (3 x 3
// coordinates) and the soft arm (3 x 2), each at a bent posture with a normal force at the
// middle of segment 2. Run:
//   estimation_benchmark --benchmark_filter=Contact --benchmark_repetitions=5
//                        --benchmark_report_aggregates_only=true
// Measured (CPU-time medians of 5, Release, 2 cores at 2.1 GHz shared with a build, so wall
// times were up to 1.5x higher): InferContact 190-200 us on the paper's arm, 167-174 us on
// the soft arm; Localise 823-838 us and 1553-1571 us: InferContact is ~4x faster on the
// paper's arm and ~9x on the soft arm.

#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "estimation/contact_inference.h"
#include "estimation/localisation.h"
#include "problems/kinematics.h"
#include "problems/model_io.h"

namespace softdob {
namespace {

struct Case {
  Model model;
  Eigen::VectorXd q, tau;
  Eigen::MatrixXd cov;
};

// arm: "paper_arm" or "soft_arm" (data/models). A normal force R (x1, x2, 0) at s = 0.5 of
// segment 2 (0.6 N on the paper's arm, 0.1 N on the soft arm: their push ranges' middles)
// and a noise of 1 % of it per coordinate, (f / 100)^2 I, noise-free tau.
const Case& ContactCase(const std::string& arm) {
  static std::map<std::string, Case> cache;
  auto it = cache.find(arm);
  if (it != cache.end()) return it->second;
  Case c;
  c.model = ReadModelFile(std::string(SOFTDOB_SOURCE_DIR) + "/data/models/" + arm + ".yaml");
  const int nq = c.model.nq();
  c.q.resize(nq);
  double f = 0.6;
  if (nq == 9) {
    c.q << 0.004, -0.006, 0.001, 0.007, 0.003, -0.0005, -0.005, 0.008, 0.0008;
  } else {
    c.q << 0.004, -0.003, 0.003, 0.002, -0.004, 0.003;
    f = 0.1;
  }
  Kinematics kin;
  CalcKinematics(c.model, c.q, &kin);
  Eigen::Matrix3Xd jv;
  Eigen::Matrix3d r;
  CalcBodyPoint(c.model, c.q, kin, 1, 0.5, &jv, nullptr, &r);
  c.tau = jv.transpose() * (r * Eigen::Vector3d(0.8 * f, -0.6 * f, 0.0));
  c.cov = (f / 100) * (f / 100) * Eigen::MatrixXd::Identity(nq, nq);
  return cache.emplace(arm, c).first->second;
}

void BM_ContactInference(benchmark::State& state, const std::string& arm) {
  const Case& c = ContactCase(arm);
  const ContactInferenceOptions options;
  for (auto _ : state) {
    const ContactInference r = InferContact(c.model, c.q, c.tau, c.cov, options);
    benchmark::DoNotOptimize(r.best.s);
  }
  state.counters["nq"] = c.model.nq();
}

void BM_ContactLocaliser(benchmark::State& state, const std::string& arm) {
  const Case& c = ContactCase(arm);
  const ContactLocaliser localiser(c.model);
  for (auto _ : state) {
    const Localisation r = localiser.Localise(c.q, c.tau, c.cov);
    benchmark::DoNotOptimize(r.best.s);
  }
  state.counters["nq"] = c.model.nq();
}

constexpr auto kUs = benchmark::kMicrosecond;
BENCHMARK_CAPTURE(BM_ContactInference, paper_arm, std::string("paper_arm"))->Unit(kUs);
BENCHMARK_CAPTURE(BM_ContactLocaliser, paper_arm, std::string("paper_arm"))->Unit(kUs);
BENCHMARK_CAPTURE(BM_ContactInference, soft_arm, std::string("soft_arm"))->Unit(kUs);
BENCHMARK_CAPTURE(BM_ContactLocaliser, soft_arm, std::string("soft_arm"))->Unit(kUs);

}  // namespace
}  // namespace softdob
