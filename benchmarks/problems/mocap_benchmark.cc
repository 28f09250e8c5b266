// Motion capture in (problems/mocap_import.h): a 100 Hz, 60 s export of the paper's
// 3-segment robot (Motive 1.23, millimetres, Y-up, 6 decimals as Motive writes, marker
// columns, 0.2 mm / 0.2 deg noise, 1 % of one body's frames dropped) read, gap-filled and fitted to q: the work of
// softdob_frames on it (target: under 1 s; issue 20), and one frame set's fit (the online
// call).

#include <benchmark/benchmark.h>

#include <random>

#include "problems/mocap_import.h"
#include "problems/scenarios.h"
#include "tests/problems/mocap_test_util.h"

namespace softdob {
namespace {

struct MocapData {
  Model model = MakePaperSimulationModel();
  FrameRecording truth;
  std::string text;
  MocapData() {
    const std::vector<double> t = testing::Times(6000, 100.0);
    truth = testing::RecordingFromQ(model, t, testing::SmoothQ(model, t, 0.05), testing::YUpBase());
    // Lab-level noise (0.2 mm, 0.2 deg per body, seeded): every frame unreachable, so the
    // least-squares refinement iterates as it would on real data.
    std::mt19937_64 rng(20);
    std::normal_distribution<double> normal;
    for (auto& poses : truth.poses) {
      for (RigidPose& X : poses) {
        X.position += 2e-4 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        const Eigen::Vector3d w = 0.2 * M_PI / 180 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        X.rotation = X.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()));
      }
    }
    for (int k = 100; k < 6000; k += 100) truth.missing[k][2] = 1;  // 59 dropped frames
    MotiveExportOptions o;
    o.length_units = "Millimeters";
    text = FormatMotiveCsv(truth, o);
  }
};

const MocapData& Data() {
  static const MocapData data;
  return data;
}

void BM_MotiveImport60s(benchmark::State& state) {
  const MocapData& d = Data();
  for (auto _ : state) {
    FrameRecording r = ParseMotiveCsv(d.text, "take.csv", testing::MapFor(d.truth));
    FillDroppedFrames(0.05, &r);
    double sum = 0;
    for (int k = 0; k < r.samples(); ++k) {
      if (r.Complete(k)) sum += FitFrameSet(d.model, r.poses[k]).q[0];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["frames"] = static_cast<double>(d.truth.samples());
  state.counters["bytes"] = static_cast<double>(d.text.size());
}
BENCHMARK(BM_MotiveImport60s)->Unit(benchmark::kMillisecond);

void BM_MotiveParse60s(benchmark::State& state) {
  const MocapData& d = Data();
  for (auto _ : state) {
    FrameRecording r = ParseMotiveCsv(d.text, "take.csv", testing::MapFor(d.truth));
    benchmark::DoNotOptimize(r.t.data());
  }
}
BENCHMARK(BM_MotiveParse60s)->Unit(benchmark::kMillisecond);

void BM_FitFrameSet(benchmark::State& state) {
  const MocapData& d = Data();
  for (auto _ : state) {
    FrameFit fit = FitFrameSet(d.model, d.truth.poses[1234]);
    benchmark::DoNotOptimize(fit.q.data());
  }
}
BENCHMARK(BM_FitFrameSet)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace softdob
