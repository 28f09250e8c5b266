// The online observers under a lab-quality stream (issue 10): 5 % NaN samples, dropped
// frames, jittered and duplicated timestamps. The estimate must stay finite, bad samples
// must be rejected with a status, and once the disturbance ends the estimate must return
// to the clean-stream estimate (the observer error decays like exp(-int gamma)).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "estimation/disturbance_observer.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"

namespace softdob {
namespace {

struct Stream {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, u;
};

Stream Clean(const SimulationLog& log) {
  Stream s;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    s.t.push_back(log.t[k]);
    s.q.push_back(log.q.row(k).transpose());
    s.u.push_back(log.u.row(k).transpose());
  }
  return s;
}

// Disturbs samples with t in [t0, t1): NaN in a random q entry (5 %), dropped frames (5 %),
// timestamp jitter of +-2 ms, and duplicated timestamps (2 %).
Stream Disturbed(const Stream& clean, double t0, double t1, uint64_t seed, int* bad) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Stream s;
  *bad = 0;
  for (size_t k = 0; k < clean.t.size(); ++k) {
    double t = clean.t[k];
    Eigen::VectorXd q = clean.q[k];
    if (t >= t0 && t < t1) {
      const double r = uni(rng);
      if (r < 0.05) continue;  // dropped frame
      if (r < 0.10) {
        q[static_cast<int>(uni(rng) * q.size()) % q.size()] = std::numeric_limits<double>::quiet_NaN();
        ++*bad;
      }
      t += 0.002 * (2 * uni(rng) - 1);  // jitter, always keeps the order at 100 Hz
      if (r > 0.98 && !s.t.empty()) {
        s.t.push_back(s.t.back());  // duplicated timestamp
        s.q.push_back(q);
        s.u.push_back(clean.u[k]);
        ++*bad;
      }
    }
    s.t.push_back(t);
    s.q.push_back(q);
    s.u.push_back(clean.u[k]);
  }
  return s;
}

class RobustnessTest : public ::testing::TestWithParam<bool> {};

TEST_P(RobustnessTest, BadSamplesAreRejectedAndTheEstimateRecovers) {
  const bool variable = GetParam();
  static const SimulationLog log = Simulate(MakeSimulation1(Simulation1NominalLoad()));
  ASSERT_TRUE(log.ok);
  const Model& model = MakePaperSimulationModel();
  const Stream clean = Clean(log);
  int bad = 0;
  const Stream noisy = Disturbed(clean, 2.0, 12.0, 5, &bad);
  ASSERT_GT(bad, 20);
  auto make = [&] {
    return variable ? MakeVariableGainObserver(model, VariableGainParams{})
                    : MakeConstantGainObserver(model, 10.0);
  };
  auto a = make(), b = make();
  ASSERT_EQ(a->Reset(clean.t[0], clean.q[0], clean.u[0]), UpdateStatus::kOk);
  ASSERT_EQ(b->Reset(noisy.t[0], noisy.q[0], noisy.u[0]), UpdateStatus::kOk);
  // Run both streams side by side in time; compare at the clean samples after 20 s.
  size_t j = 1;
  int rejected = 0;
  double max_diff_late = 0.0;
  for (size_t k = 1; k < clean.t.size(); ++k) {
    ASSERT_EQ(a->Update(clean.t[k], clean.q[k], clean.u[k]), UpdateStatus::kOk);
    while (j < noisy.t.size() && noisy.t[j] <= clean.t[k] + 1e-12) {
      const UpdateStatus st = b->Update(noisy.t[j], noisy.q[j], noisy.u[j]);
      if (st != UpdateStatus::kOk) {
        ++rejected;
        EXPECT_TRUE(st == UpdateStatus::kNonFiniteSample || st == UpdateStatus::kNonIncreasingTime)
            << UpdateStatusName(st);
      }
      ++j;
    }
    ASSERT_TRUE(b->estimate().tau_hat.allFinite()) << "t = " << clean.t[k];
    if (clean.t[k] >= 20.0) {
      max_diff_late =
          std::max(max_diff_late, (a->estimate().tau_hat - b->estimate().tau_hat).norm());
    }
  }
  EXPECT_EQ(rejected, bad);  // every NaN and every duplicate, nothing else
  // 8 s after the disturbance: exp(-10 * 8) for eq. (11); eq. (12)'s gain is >= gamma0/2
  // at rest and its filter forgets with pole 10: both far below 1e-9 N.
  EXPECT_LT(max_diff_late, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Observers, RobustnessTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "variable" : "constant"; });

}  // namespace
}  // namespace softdob
