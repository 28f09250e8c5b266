#ifndef SOFTDOB_BENCHMARKS_REPRODUCE_CLAIMS_H_
#define SOFTDOB_BENCHMARKS_REPRODUCE_CLAIMS_H_

// The registry of softdob_reproduce: each group of the paper's claims is a function that
// runs the experiments with the real code and returns one Claim per id. A new issue adds
// a .cc file to this folder with
//     SOFTDOB_REGISTER_CLAIMS(my_group, MyGroupFunction);
// and lists it in CMakeLists.txt; the program runs every registered group in name order.
// Every claim id needs an entry in bands.yaml (its pass band; ReadBandFile below).

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace softdob::reproduce {

struct Claim {
  std::string id;     // e.g. "sim1.max_steady_state_error.constant"
  std::string paper;  // the paper's figure or statement
  double value = 0.0;
  std::string unit;   // "N", "1" (dimensionless), ...
  std::string note;   // how it was measured; why it differs from the paper
  // A claim scored on several evaluation seeds: value is their mean and per_seed the
  // values, in the order of Context::heldout_seeds (results.json: per_seed, range).
  std::vector<double> per_seed = {};
};

struct Context {
  bool quick = false;  // --quick: 10 runs per Monte Carlo instead of 100
  int threads = 2;
  uint64_t seed = 1;
  std::string out;     // output folder (groups may write extra files there)
  // The held-out protocol's evaluation seeds (empty: the group's own, EvaluationSeeds()
  // of problems/mujoco_protocol.h, the first only with quick). Another list is for
  // trying a change on tuning seeds (303, 404, 505) without looking at evaluation ones.
  std::vector<uint64_t> heldout_seeds;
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

// A claim's pass band for one kind of run: the value must lie in [lo, hi] (inclusive; lo
// may be -inf, hi +inf, not both). NaN is never inside.
struct Band {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool Contains(double v) const { return v >= lo && v <= hi; }
};

// One entry of the band file: a band for the full run, one for --quick, and where they
// come from (the goal where it is met; else the measured value with its margin).
struct BandEntry {
  Band full, quick;
  // The goal's region where the claim has one (has_goal): every band must contain it, so
  // that reaching the goal passes (bands_test.py checks the rule of the file's header).
  bool has_goal = false;
  Band goal;
  std::string why;
  const Band& For(bool quick_run) const { return quick_run ? quick : full; }
};

// The band file (benchmarks/reproduce/bands.yaml), one exact claim id per entry:
//     detect.false_alarm_rate:
//       full: [0.001, 0.01]     # [lo, hi]; .inf / -.inf for an open side
//       quick: [0.0005, 0.02]
//       why: "..."
//       goal: [0.95, 1]         # optional: the region the claim aims at
// Throws InputError ("FILE:LINE: ID.FIELD: message") for a file that cannot be read, bad
// YAML, an entry that is not a map, a missing or unknown field, a bound that is not a
// number (or NaN, or lo = +inf, hi = -inf), lo > hi, a band open on both sides (it would
// check only for NaN), an empty `why`, or a duplicate id.
std::map<std::string, BandEntry> ParseBandFile(const std::string& yaml, const std::string& name);
std::map<std::string, BandEntry> ReadBandFile(const std::string& path);

// A claim that fails its band check, or a band entry no claim used.
struct BandViolation {
  std::string id;
  double value = std::numeric_limits<double>::quiet_NaN();
  bool has_band = false;
  Band band;
  std::string reason;  // "outside its band", "no band", "duplicate claim id", "stale band entry"
};

// The violations of `claims` against `bands` for the run's kind (quick or full): a value
// outside its band (NaN is outside), a claim without a band, a claim id produced twice, and,
// with check_stale (a run of all groups), a band entry for an id no claim has.
std::vector<BandViolation> CheckBands(const std::vector<Claim>& claims,
                                      const std::map<std::string, BandEntry>& bands,
                                      bool quick, bool check_stale);

// "[0.95, 1]", "<= 0.2", ">= 0.9" (%.4g), as the README's table shows a band.
std::string FormatBand(const Band& band);

}  // namespace softdob::reproduce

#endif  // SOFTDOB_BENCHMARKS_REPRODUCE_CLAIMS_H_
