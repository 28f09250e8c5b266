#include "benchmarks/reproduce/claims.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "problems/errors.h"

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

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The band file's parser: every failure names the file, the line and the field.
class BandParser {
 public:
  explicit BandParser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& msg) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(file_, line, field, msg);
  }

  // A bound: a number, .inf or -.inf; NaN is refused.
  double Bound(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail(n, field, "expected a number (or .inf / -.inf)");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, field, "expected a number (or .inf / -.inf), got '" + n.Scalar() + "'");
    }
    if (std::isnan(v)) Fail(n, field, "a bound cannot be NaN");
    return v;
  }

  // [lo, hi] with -inf <= lo <= hi <= inf, lo < inf, hi > -inf, not both open.
  Band ParseBand(const YAML::Node& entry, const std::string& id, const char* key) const {
    const std::string field = id + "." + key;
    const YAML::Node n = entry[key];
    if (!n.IsDefined() || n.IsNull()) Fail(entry, field, "required field is missing");
    if (!n.IsSequence() || n.size() != 2) {
      Fail(n, field, "expected [lo, hi] (two numbers; .inf / -.inf for an open side)");
    }
    Band b{Bound(n[0], field + "[0]"), Bound(n[1], field + "[1]")};
    if (b.lo == kInf) Fail(n, field + "[0]", "the lower bound cannot be +inf");
    if (b.hi == -kInf) Fail(n, field + "[1]", "the upper bound cannot be -inf");
    if (b.lo > b.hi) Fail(n, field, "lo > hi");
    if (b.lo == -kInf && b.hi == kInf) {
      Fail(n, field, "open on both sides: it would check only for NaN; give a bound");
    }
    return b;
  }

  std::map<std::string, BandEntry> Parse(const YAML::Node& root) const {
    if (!root.IsMap()) Fail(root, "", "expected a map from claim ids to bands at the top level");
    std::map<std::string, BandEntry> bands;
    for (const auto& kv : root) {
      const std::string id = kv.first.Scalar();
      const YAML::Node& entry = kv.second;
      if (id.empty()) Fail(kv.first, "", "empty claim id");
      if (bands.count(id)) Fail(kv.first, id, "duplicate claim id");
      if (!entry.IsMap()) Fail(entry, id, "expected a map with full, quick and why");
      for (const auto& field : entry) {
        const std::string k = field.first.Scalar();
        if (k != "full" && k != "quick" && k != "why" && k != "goal") {
          Fail(field.first, id + "." + k, "unknown field (expected full, quick, why, goal)");
        }
      }
      BandEntry e;
      e.full = ParseBand(entry, id, "full");
      e.quick = ParseBand(entry, id, "quick");
      if (entry["goal"].IsDefined()) {
        e.has_goal = true;
        e.goal = ParseBand(entry, id, "goal");
      }
      const YAML::Node why = entry["why"];
      if (!why.IsDefined() || why.IsNull()) Fail(entry, id + ".why", "required field is missing");
      if (!why.IsScalar() || why.Scalar().empty()) {
        Fail(why, id + ".why", "expected a non-empty string saying where the band comes from");
      }
      e.why = why.Scalar();
      bands.emplace(id, std::move(e));
    }
    return bands;
  }

 private:
  std::string file_;
};

}  // namespace

std::map<std::string, BandEntry> ParseBandFile(const std::string& yaml, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw InputError(name, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  try {
    return BandParser(name).Parse(root);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line + 1, "", std::string("malformed band file: ") + e.what());
  }
}

std::map<std::string, BandEntry> ReadBandFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the band file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseBandFile(ss.str(), path);
}

std::vector<BandViolation> CheckBands(const std::vector<Claim>& claims,
                                      const std::map<std::string, BandEntry>& bands,
                                      bool quick, bool check_stale) {
  std::vector<BandViolation> out;
  std::set<std::string> seen;
  for (const Claim& c : claims) {
    BandViolation v;
    v.id = c.id;
    v.value = c.value;
    const auto it = bands.find(c.id);
    if (it != bands.end()) {
      v.has_band = true;
      v.band = it->second.For(quick);
    }
    if (!seen.insert(c.id).second) {
      v.reason = "duplicate claim id";
    } else if (!v.has_band) {
      v.reason = "no band";
    } else if (!v.band.Contains(c.value)) {
      v.reason = "outside its band";
    } else {
      continue;
    }
    out.push_back(v);
  }
  if (!check_stale) return out;
  for (const auto& [id, entry] : bands) {
    if (seen.count(id)) continue;
    BandViolation v;
    v.id = id;
    v.has_band = true;
    v.band = entry.For(quick);
    v.reason = "stale band entry (no claim has this id)";
    out.push_back(v);
  }
  return out;
}

std::string FormatBand(const Band& b) {
  char buf[96];
  if (b.lo == -kInf && b.hi == kInf) return "any";
  if (b.lo == -kInf) {
    std::snprintf(buf, sizeof(buf), "<= %.4g", b.hi);
  } else if (b.hi == kInf) {
    std::snprintf(buf, sizeof(buf), ">= %.4g", b.lo);
  } else {
    std::snprintf(buf, sizeof(buf), "[%.4g, %.4g]", b.lo, b.hi);
  }
  return buf;
}

}  // namespace softdob::reproduce
