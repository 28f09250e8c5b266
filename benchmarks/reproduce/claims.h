#ifndef SOFTDOB_BENCHMARKS_REPRODUCE_CLAIMS_H_
#define SOFTDOB_BENCHMARKS_REPRODUCE_CLAIMS_H_

// The registry of softdob_reproduce: each group of the paper's claims is a function that
// runs the experiments with the real code and returns one Claim per id. A new issue adds
// a .cc file to this folder with
//     SOFTDOB_REGISTER_CLAIMS(my_group, MyGroupFunction);
// and lists it in CMakeLists.txt; the program runs every registered group in name order.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace softdob::reproduce {

struct Claim {
  std::string id;     // e.g. "sim1.max_steady_state_error.constant"
  std::string paper;  // the paper's figure or statement
  double value = 0.0;
  std::string unit;   // "N", "1" (dimensionless), ...
  std::string note;   // how it was measured; why it differs from the paper
};

struct Context {
  bool quick = false;  // --quick: 10 runs per Monte Carlo instead of 100
  int threads = 2;
  uint64_t seed = 1;
  std::string out;     // output folder (groups may write extra files there)
  int MonteCarloRuns() const { return quick ? 10 : 100; }
};

using ClaimGroupFunction = std::function<std::vector<Claim>(const Context&)>;

struct ClaimGroup {
  std::string name;
  ClaimGroupFunction run;
};

// All registered groups, sorted by name.
std::vector<ClaimGroup> RegisteredGroups();

struct ClaimRegistrar {
  ClaimRegistrar(const std::string& name, ClaimGroupFunction fn);
};

#define SOFTDOB_REGISTER_CLAIMS(name, fn) \
  static ::softdob::reproduce::ClaimRegistrar softdob_claims_registrar_##name(#name, fn)

// Runs fn(i) for i in [0, n) on `threads` std::threads (an atomic work counter). fn must
// write only to its own index's slot, so results do not depend on the thread count.
void ParallelFor(int n, int threads, const std::function<void(int)>& fn);

// Deterministic uniform numbers in [lo, hi) for (seed, stream, index): SplitMix64, the
// same on every platform and independent of the thread that draws them.
double Uniform(uint64_t seed, uint64_t stream, uint64_t index, double lo, double hi);

}  // namespace softdob::reproduce

#endif  // SOFTDOB_BENCHMARKS_REPRODUCE_CLAIMS_H_
