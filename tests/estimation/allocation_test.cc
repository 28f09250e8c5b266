// Update() allocates nothing: a counting global operator new (this binary only).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "estimation/cartesian_force.h"
#include "estimation/disturbance_observer.h"
#include "tests/estimation/test_util.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace softdob {
namespace {

class CountAllocations {
 public:
  CountAllocations() {
    g_allocations = 0;
    g_counting = true;
  }
  ~CountAllocations() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

void RunSteps(DisturbanceObserver* obs, bool irregular) {
  const Eigen::VectorXd u = testing::PaperInput();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  ASSERT_EQ(obs->Reset(0.0, q, u), UpdateStatus::kOk);
  // Warm-up step (the filter caches its exponential for this dt).
  q.setConstant(1e-3);
  ASSERT_EQ(obs->Update(0.01, q, u), UpdateStatus::kOk);
  long allocations = 0;
  {
    CountAllocations counter;
    double t = 0.01;
    for (int k = 0; k < 200; ++k) {
      t += irregular ? 0.005 + 0.001 * (k % 7) : 0.01;
      for (int i = 0; i < 6; ++i) q[i] = 0.05 * std::sin(0.3 * t + i);
      const UpdateStatus s = obs->Update(t, q, u);
      if (s != UpdateStatus::kOk) break;
    }
    // Rejected samples allocate nothing either.
    q[0] = std::nan("");
    obs->Update(t + 1.0, q, u);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(obs->accepted_steps(), 201);
}

TEST(Allocation, ConstantGainUpdateAllocatesNothing) {
  auto obs = MakeConstantGainObserver(testing::PaperModel(), 10.0);
  RunSteps(obs.get(), false);
}

TEST(Allocation, VariableGainUpdateAllocatesNothing) {
  auto obs = MakeVariableGainObserver(testing::PaperModel(), VariableGainParams{});
  RunSteps(obs.get(), false);
}

// Irregular dt recomputes the filter's 5x5 exponential (fixed-size, on the stack).
TEST(Allocation, VariableGainIrregularStepsAllocateNothing) {
  auto obs = MakeVariableGainObserver(testing::PaperModel(), VariableGainParams{});
  RunSteps(obs.get(), true);
}

// Dense (non-block-diagonal) D: the LLT solve is in place too.
TEST(Allocation, DenseDampingAllocatesNothing) {
  Model model = testing::PaperModel();
  for (int i = 0; i + 1 < 6; ++i) model.damping(i, i + 1) = model.damping(i + 1, i) = 0.4;
  auto obs = MakeVariableGainObserver(model, VariableGainParams{});
  RunSteps(obs.get(), false);
}

TEST(Allocation, CartesianMapAllocatesNothing) {
  const Model model = testing::PaperModel();
  CartesianForceMapper mapper(model);
  Eigen::VectorXd q(6), tau(6);
  q << 0.05, -0.02, 0.03, 0.04, -0.06, 0.01;
  tau << 0.1, 0.2, -0.1, 0.05, 0.0, 0.0;
  mapper.Map(q, tau, 1, 0.5);
  long allocations = 0;
  {
    CountAllocations counter;
    for (int k = 0; k < 10; ++k) mapper.Map(q, tau, k % 3, 0.5);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace softdob
