// Allocations of the online calls after their warm-up: none in DisturbanceObserver::Update
// (the nominal and the learned observers, exact and sparse GP corrections), GP Predict with
// a PredictWorkspace (exact and sparse), CartesianForceMapper::Map, and Estimator::Update
// (with covariance and detection); ContactDetector::Update allocates only at the samples
// that declare an event, Estimator::Update only at those that declare or end one or refine
// the open event's localisation (EstimatorOutput::refined).
//
// How allocations are counted (this binary only): Eigen allocates with std::malloc
// (Memory.h: aligned_malloc), not operator new, so counting operator new alone sees none
// of Eigen's heap buffers. Counted here at the malloc level instead:
//  - without ASan: this binary defines malloc, calloc, realloc, free and the aligned
//    allocators (glibc supports replacing them), forwarding to glibc's own __libc_*;
//    libstdc++'s operator new calls malloc, so it is counted too;
//  - under ASan (which intercepts malloc itself): the sanitizer's allocation hook
//    (__sanitizer_install_malloc_and_free_hooks), called for malloc and operator new.

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <random>
#include <vector>

#include "estimation/cartesian_force.h"
#include "estimation/contact_detector.h"
#include "estimation/disturbance_observer.h"
#include "estimation/estimator.h"
#include "estimation/learned_observer.h"
#include "learning/multi_output_gp.h"
#include "learning/predict_workspace.h"
#include "tests/estimation/test_util.h"

#if defined(__SANITIZE_ADDRESS__)
#define SOFTDOB_COUNT_BY_ASAN_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SOFTDOB_COUNT_BY_ASAN_HOOK 1
#endif
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void CountOne() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

#ifdef SOFTDOB_COUNT_BY_ASAN_HOOK
// sanitizer/allocator_interface.h (clang's; GCC 12 exports the function but ships no header).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, size_t), void (*free_hook)(const volatile void*));
namespace {
void OnMalloc(const volatile void*, size_t) { CountOne(); }
void OnFree(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(OnMalloc, OnFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* p);
void* malloc(size_t size) noexcept {
  CountOne();
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) noexcept {
  CountOne();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) noexcept {
  CountOne();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(size_t alignment, size_t size) noexcept {
  CountOne();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) noexcept {
  CountOne();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) noexcept {
  CountOne();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif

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

// The counter itself: it sees an Eigen heap buffer (std::malloc) and operator new.
volatile double g_sink = 0.0;
TEST(Allocation, TheCounterSeesEigenBuffersAndOperatorNew) {
  long eigen = 0, plain_new = 0;
  {
    CountAllocations counter;
    Eigen::VectorXd v = Eigen::VectorXd::Constant(1000, 1.0);
    g_sink = g_sink + v.sum();
    eigen = counter.count();
  }
  {
    CountAllocations counter;
    auto p = std::make_unique<double[]>(100);
    p[0] = g_sink;
    g_sink = p[0] + 1.0;
    plain_new = counter.count();
  }
  EXPECT_EQ(eigen, 1);
  EXPECT_EQ(plain_new, 1);
}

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

// Map and MapTips allocate nothing after a warm-up call on each segment. Eigen's JacobiSVD of
// a dynamic 3 x nq Jc allocates in its QR preconditioner (1 allocation per call at segment
// 0, 3 at segments 1 and 2, measured before the fix); the mapper now runs it on a matrix
// whose column count is bounded at compile time (cartesian_force.h). Catches the dynamic
// SVD back in the path, and any per-call temporary.
TEST(Allocation, CartesianMapAllocatesNothing) {
  const Model model = testing::PaperModel();
  CartesianForceMapper mapper(model);
  Eigen::VectorXd q(6), tau(6);
  q << 0.05, -0.02, 0.03, 0.04, -0.06, 0.01;
  tau << 0.1, 0.2, -0.1, 0.05, 0.0, 0.0;
  for (int segment = 0; segment < 3; ++segment) mapper.Map(q, tau, segment, 0.5);
  long allocations = 0;
  {
    CountAllocations counter;
    for (int k = 0; k < 10; ++k) mapper.Map(q, tau, k % 3, 0.5);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  std::vector<CartesianForce> tips;
  mapper.MapTips(q, tau, &tips);
  {
    CountAllocations counter;
    for (int k = 0; k < 10; ++k) mapper.MapTips(q, tau, &tips);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

// --- Learning: GP Predict with a PredictWorkspace ---------------------------------------

// A 6-input, 6-output GP conditioned (fixed hyperparameters, no fit) on N points of a
// smooth function; num_inducing > 0: the VFE sparse model.
std::unique_ptr<learning::MultiOutputGp> MakeGp(int n, int num_inducing) {
  learning::GpOptions o;
  o.num_inducing = num_inducing;
  auto gp = std::make_unique<learning::MultiOutputGp>(o);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  Eigen::MatrixXd X(n, 6), Y(n, 6);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 6; ++d) X(i, d) = u(rng);
    for (int j = 0; j < 6; ++j) Y(i, j) = std::sin(30 * X(i, j)) + 0.1 * X(i, (j + 1) % 6);
  }
  std::vector<learning::Hyperparameters> h(6);
  for (auto& hj : h) {
    hj.log_signal_variance = 0.0;
    hj.log_length_scales = Eigen::VectorXd::Constant(6, std::log(0.03));
    hj.log_noise_variance = std::log(1e-4);
  }
  gp->Compute(X, Y, h);
  return gp;
}

// k Predict calls at different queries after one warm-up call; returns the allocations.
long CountPredictAllocations(const learning::MultiOutputGp& gp, bool variance, int k) {
  learning::PredictWorkspace ws;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(6, 0.01), mean, var;
  gp.Predict(x, &mean, variance ? &var : nullptr, &ws);
  double sum = 0.0;
  long allocations = 0;
  {
    CountAllocations counter;
    for (int i = 0; i < k; ++i) {
      for (int d = 0; d < 6; ++d) x[d] = 0.04 * std::sin(0.7 * i + d);
      gp.Predict(x, &mean, variance ? &var : nullptr, &ws, /*include_noise=*/i % 2 == 1);
      sum += mean[0] + (variance ? var[5] : 0.0);
    }
    allocations = counter.count();
  }
  EXPECT_TRUE(std::isfinite(sum));
  return allocations;
}

TEST(Allocation, ExactGpPredictAllocatesNothing) {
  const auto gp = MakeGp(300, 0);
  ASSERT_FALSE(gp->is_sparse());
  EXPECT_EQ(CountPredictAllocations(*gp, true, 50), 0);
  EXPECT_EQ(CountPredictAllocations(*gp, false, 50), 0);
  // The single-output entry point with its raw pointers, too.
  const learning::ExactGp& one = gp->exact_output(2);
  learning::PredictWorkspace ws;
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(6, -0.02);
  double mean = 0.0, var = 0.0;
  one.Predict(x.data(), &mean, &var, &ws);
  long allocations = 0;
  {
    CountAllocations counter;
    for (int i = 0; i < 20; ++i) one.Predict(x.data(), &mean, &var, &ws);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(var, 0.0);
}

TEST(Allocation, SparseGpPredictAllocatesNothing) {
  const auto gp = MakeGp(300, 40);
  ASSERT_TRUE(gp->is_sparse());
  ASSERT_EQ(gp->sparse_output(0).num_inducing(), 40);
  EXPECT_EQ(CountPredictAllocations(*gp, true, 50), 0);
  EXPECT_EQ(CountPredictAllocations(*gp, false, 50), 0);
}

// --- The learned observer: Update with a GP correction --------------------------------

TEST(Allocation, LearnedObserverUpdateAllocatesNothing) {
  const Model model = testing::PaperModel();
  for (int num_inducing : {0, 20}) {
    std::shared_ptr<learning::MultiOutputGp> gp = MakeGp(60, num_inducing);
    auto c = MakeLearnedConstantGainObserver(
        model, 10.0, std::make_shared<GpCorrection>(gp, model.nq(), model.nu()));
    RunSteps(c.get(), false);
    auto v = MakeLearnedVariableGainObserver(
        model, VariableGainParams{}, std::make_shared<GpCorrection>(gp, model.nq(), model.nu()));
    RunSteps(v.get(), true);
    // The GP input [q; u_scale u].
    GpInputOptions qu;
    qu.input = GpInput::kQU;
    learning::GpOptions o;
    auto gp12 = std::make_shared<learning::MultiOutputGp>(o);
    Eigen::MatrixXd X = Eigen::MatrixXd::Random(30, 12) * 0.05, Y = Eigen::MatrixXd::Random(30, 6) * 0.01;
    std::vector<learning::Hyperparameters> h(6);
    for (auto& hj : h) {
      hj.log_length_scales = Eigen::VectorXd::Constant(12, std::log(0.05));
      hj.log_noise_variance = std::log(1e-4);
    }
    gp12->Compute(X, Y, h);
    auto l = MakeLearnedConstantGainObserver(
        model, 10.0, std::make_shared<GpCorrection>(gp12, model.nq(), model.nu(), qu));
    RunSteps(l.get(), false);
  }
}

// --- ContactDetector::Update ----------------------------------------------------------

// A scripted tau_hat through a first-order observer (gamma = 5 1/s, h = 0.01 s, sampled
// exactly, as in detection_test.cc), 6 coordinates, sd ~0.1 N, |f| = 0.71 N (d2 ~ 50 under
// load; ON 16.8, OFF 5.3): contact 1 on [1, 3), a 0.05 s blip of 3 f at 7 s (d2 peaks at
// ~22 and is back under OFF within ~0.19 s: a candidate, discarded before min_duration =
// 0.3 s), contact 2 on [9, 11), idle to 15 s.
struct DetectorScript {
  static constexpr int nq = 6;
  static constexpr double h = 0.01, gamma = 5.0;
  Eigen::MatrixXd cov = 1e-2 * Eigen::MatrixXd::Identity(nq, nq);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq), tau = Eigen::VectorXd::Zero(nq);
  Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(nq, 0.5, -0.3);
  DetectorScript() {
    for (int i = 0; i + 1 < nq; ++i) cov(i, i + 1) = cov(i + 1, i) = 2e-3;
  }
  static DetectorOptions Options() {
    DetectorOptions o;
    o.method = DetectionMethod::kThreshold;
    o.min_duration = 0.3;
    return o;
  }
  static double Load(double t) {
    if (t >= 1.0 && t < 3.0) return 1.0;
    if (t >= 7.0 && t < 7.05) return 3.0;
    if (t >= 9.0 && t < 11.0) return 1.0;
    return 0.0;
  }
  // Advances tau to sample k (k = 0: rest; the load held over each step) and updates d.
  DetectorSample Step(ContactDetector* d, int k) {
    const double t = k * h, a = std::exp(-gamma * h);
    if (k > 0) tau = a * tau + (1 - a) * Load(t - h + 1e-9) * f;
    return d->Update(t, q, tau, cov, gamma);
  }
};

// After the first event, ContactDetector::Update allocates only where an event is declared
// (events_.push_back copies the candidate's four vectors, plus the events vector's growth:
// at most 5); a candidate start, including a false alarm that never becomes an event, reuses
// the candidate's buffers (measured 4 allocations per start before the fix), and every
// other sample (idle, inside a candidate or an event, its end) allocates nothing.
TEST(Allocation, ContactDetectorAllocatesOnlyToDeclareAnEvent) {
  DetectorScript s;
  ContactDetector d(s.nq, DetectorScript::Options());
  int k = 0;
  // Warm-up: to 6 s, the first event declared and ended.
  for (; k * s.h < 6.0 - 1e-9; ++k) s.Step(&d, k);
  ASSERT_EQ(d.events().size(), 1u);
  ASSERT_FALSE(d.events()[0].open);
  // Then sample by sample to 15 s, each sample classified from the detector's outputs: a
  // candidate starts at an above-ON sample outside a candidate or an event; the candidate
  // ends when it is declared or d2 falls below OFF.
  bool in_candidate = false;
  int starts = 0, declarations = 0;
  long total = 0;
  for (; k * s.h < 15.0; ++k) {
    long n = 0;
    DetectorSample r;
    {
      CountAllocations counter;
      r = s.Step(&d, k);
      n = counter.count();
    }
    total += n;
    const double t = k * s.h;
    if (r.event_declared) {
      ++declarations;
      in_candidate = false;
      EXPECT_LE(n, 5) << "declaration at t = " << t;
      RecordProperty("allocations_declaring_second_event", static_cast<int>(n));
    } else if (!in_candidate && !r.in_contact && r.above_on) {
      ++starts;
      in_candidate = true;
      EXPECT_EQ(n, 0) << "candidate start at t = " << t;
    } else {
      if (in_candidate && r.statistic <= d.off_threshold()) in_candidate = false;
      EXPECT_EQ(n, 0) << "t = " << t;
    }
  }
  EXPECT_EQ(starts, 2);  // the blip at 7 s and contact 2 at ~9.2 s
  EXPECT_EQ(declarations, 1);
  EXPECT_LE(total, 5);
  d.Finish();
  ASSERT_EQ(d.events().size(), 2u);
  EXPECT_FALSE(d.events()[1].open);
  EXPECT_GT(d.events()[1].t_start, 9.0);
  EXPECT_LT(d.events()[1].t_start, 9.3);
}

}  // namespace
}  // namespace softdob

namespace softdob {
namespace {

// The Estimator streaming a noisy quasi-static arm (eq. 2) with a 4 s load: with a
// covariance model, two body points, detection and localisation, Update allocates nothing
// after the first call except at the sample that declares the event (the detector's list),
// the one that ends it (the contact inference, the stored event) and the samples that
// localise the open event (EstimatorOutput::refined: at its declaration, then every
// contact_load.refine_interval; the inference's grid and credible set allocate). Every
// other sample, in contact or not, allocates nothing: catches a per-sample temporary
// anywhere in the composition (map, covariance, force covariance, detector, the contact
// load's Push) and an inference run on samples other than those the refinement reports.
TEST(Allocation, EstimatorUpdateAllocatesNothingOutsideEventBoundaries) {
  const Model model = testing::PaperModel();
  const Eigen::VectorXd u = testing::PaperInput(), load = testing::PaperLoad();
  QuasiStaticOptions qo;
  qo.duration = 10.0;
  qo.step = 5e-3;
  QuasiStaticLog log = SimulateQuasiStatic(
      model, Eigen::VectorXd::Zero(model.nq()), [u](double) { return u; },
      [load](double t) { return (t >= 3.0 && t < 7.0 ? 0.2 * load : 0.0 * load).eval(); }, qo);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 2e-4);
  for (Eigen::Index i = 0; i < log.q.size(); ++i) log.q.data()[i] += noise(rng);
  EstimatorOptions o;
  o.gamma0 = 2.0;
  o.points = {{2, 0.6}, {1, 1.0}};
  TauCovarianceModel c;
  c.gamma = 2.0;
  c.noise_intensity = 1e-6 * Eigen::MatrixXd::Identity(6, 6);
  c.model_error = 1e-6 * Eigen::MatrixXd::Identity(6, 6);
  o.covariance = c;
  o.detector.method = DetectionMethod::kThreshold;
  o.detector.release_rate = 0.1;
  Estimator est(model, o);
  Eigen::VectorXd q(6), uk(6);
  long outside = 0, boundaries = 0, refinements = 0, in_contact = 0;
  std::vector<double> refined_at;  // [s] the samples that localised the open event
  double t_declared = -1.0, t_closed = -1.0;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    q = log.q.row(k).transpose();
    uk = log.u.row(k).transpose();
    long n = 0;
    const EstimatorOutput* out = nullptr;
    {
      CountAllocations counter;
      out = &est.Update(log.t[k], q, uk);
      n = counter.count();
    }
    ASSERT_EQ(out->status, UpdateStatus::kOk);
    if (k == 0) continue;
    if (out->detection.event_declared) t_declared = log.t[k];
    if (out->closed_event >= 0) t_closed = log.t[k];
    if (out->refined) {
      refinements += n;
      refined_at.push_back(log.t[k]);
      EXPECT_TRUE(out->detection.in_contact) << "refined outside an event at t = " << log.t[k];
    } else if (out->detection.event_declared || out->closed_event >= 0) {
      boundaries += n;
    } else {
      outside += n;
      in_contact += out->detection.in_contact;
    }
  }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(in_contact, 300);        // the counted samples include the contact
  EXPECT_GT(boundaries, 0);          // the counter sees the final inference's allocations
  EXPECT_GT(refinements, 0);         // and the refinements'
  ASSERT_EQ(est.events().size(), 1u);
  // The refinements are where the header says: the first at the declaring sample, then one
  // at the first sample at least refine_interval (0.5 s) after the previous (on the 5 ms
  // grid: 0.5 s, or one step more where rounding of t puts the 100th step just short), as
  // long as the event is open, i.e. up to the sample that closes it (min_off_duration after
  // t_end). Catches allocations excused on samples that are no refinement (`refined` set too
  // often) and a schedule that drifts, stops early or runs on after the close.
  const LocalisedEvent& le = est.events()[0];
  const double interval = o.contact_load.refine_interval;
  ASSERT_GE(refined_at.size(), 2u);
  EXPECT_EQ(refined_at.front(), t_declared);
  for (size_t i = 1; i < refined_at.size(); ++i) {
    const double dt = refined_at[i] - refined_at[i - 1];
    EXPECT_GE(dt, interval - 1e-9) << "refinement " << i;
    EXPECT_LT(dt, interval + qo.step + 1e-9) << "refinement " << i;
  }
  ASSERT_GT(t_closed, 0.0);
  EXPECT_LT(refined_at.back(), t_closed);
  EXPECT_GE(refined_at.back(), t_closed - interval - qo.step - 1e-9);
  // The event's history: those rows, then the final one at t_end.
  ASSERT_EQ(le.history.size(), refined_at.size() + 1);
  for (size_t i = 0; i < refined_at.size(); ++i) {
    EXPECT_EQ(le.history[i].t, refined_at[i]);
    EXPECT_FALSE(le.history[i].final);
  }
  EXPECT_EQ(le.history.back().t, le.event.t_end);
  EXPECT_TRUE(le.history.back().final);
}

}  // namespace
}  // namespace softdob
