#include "benchmarks/reproduce/claims.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace softdob::reproduce {
namespace {

std::vector<ClaimGroup>& Registry() {
  static std::vector<ClaimGroup> groups;
  return groups;
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

ClaimRegistrar::ClaimRegistrar(const std::string& name, ClaimGroupFunction fn) {
  Registry().push_back({name, std::move(fn)});
}

std::vector<ClaimGroup> RegisteredGroups() {
  std::vector<ClaimGroup> groups = Registry();
  std::sort(groups.begin(), groups.end(),
            [](const ClaimGroup& a, const ClaimGroup& b) { return a.name < b.name; });
  return groups;
}

void ParallelFor(int n, int threads, const std::function<void(int)>& fn) {
  threads = std::max(1, std::min(threads, n));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

double Uniform(uint64_t seed, uint64_t stream, uint64_t index, double lo, double hi) {
  const uint64_t x = SplitMix64(SplitMix64(SplitMix64(seed) ^ stream) ^ index);
  const double u = static_cast<double>(x >> 11) * 0x1.0p-53;  // [0, 1)
  return lo + (hi - lo) * u;
}

}  // namespace softdob::reproduce
