// softdob_reproduce: runs the paper's experiments with the real code, writes one entry per
// claim to DIR/results.json and DIR/results.md, and checks every claim against its pass band
// (bands.yaml: one exact id per entry, a band for the full run and one for --quick).
//
//   softdob_reproduce --out=out/reproduce          (full: 100 runs per Monte Carlo)
//   softdob_reproduce --out=out/reproduce --quick  (10 runs per Monte Carlo)
//
// Exit status: 0 when every claim is inside its band; 1 (after writing both files) when a
// claim is outside its band (NaN is outside), has no band, or, in a run of all groups, a
// band entry names an id the run did not produce; 2 for bad input (a malformed band file,
// an unknown --only group). Claim groups register themselves (claims.h); results are
// deterministic for a seed, whatever the thread count.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "benchmarks/reproduce/claims.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/internal/tool_main.h"

DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_bool(quick, false, "10 runs per Monte Carlo instead of 100.");
DEFINE_int32(threads, 0, "Worker threads (0: all cores).");
DEFINE_uint64(seed, 1, "Seed of the Monte Carlo draws.");
DEFINE_string(only, "", "Run only the claim group with this name (default: all).");
DEFINE_string(heldout_seeds, "",
              "Comma-separated evaluation seeds of the heldout group (default: its evaluation "
              "seeds, docs/evaluation.md; the first only with --quick). For trying a change on "
              "the tuning seeds 303,404,505: a run with other seeds is not a result.");
DEFINE_string(rescore, "",
              "A results.json to check again against --bands instead of running (the same "
              "values, notes and run; bands, goals and violations anew): after a band change.");
DEFINE_string(bands, SOFTDOB_SOURCE_DIR "/benchmarks/reproduce/bands.yaml",
              "The pass bands of the claims (YAML; default: the source tree's file).");

namespace softdob::reproduce {
namespace {

std::string MarkdownCell(std::string s) {
  for (size_t p = s.find('|'); p != std::string::npos; p = s.find('|', p + 2)) s.replace(p, 1, "\\|");
  return s;
}

std::string FormatValue(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// A bound in JSON: a number, or null for an open side (JSON has no infinity).
nlohmann::json BandJson(const Band& b) {
  auto bound = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return nlohmann::json::array({bound(b.lo), bound(b.hi)});
}

// Runs the selected groups (all, or --only's) in name order. An unknown --only is bad input.
std::vector<Claim> RunGroups(const Context& ctx) {
  std::vector<Claim> claims;
  bool found = FLAGS_only.empty();
  std::string names;
  for (const ClaimGroup& g : RegisteredGroups()) {
    names += (names.empty() ? "" : ", ") + g.name;
    if (!FLAGS_only.empty() && g.name != FLAGS_only) continue;
    found = true;
    const auto t0 = std::chrono::steady_clock::now();
    std::cerr << "softdob_reproduce: running " << g.name << "...\n";
    for (Claim& c : g.run(ctx)) claims.push_back(std::move(c));
    std::cerr << "softdob_reproduce: " << g.name << " done in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s\n";
  }
  if (!found) throw InputError("", 0, "--only", "no claim group '" + FLAGS_only + "' (groups: " + names + ")");
  return claims;
}

// results.json: the run, every claim with its band and in_band, and the violations.
nlohmann::json ResultsJson(const Context& ctx, double wall, const std::vector<Claim>& claims,
                           const std::map<std::string, BandEntry>& bands,
                           const std::vector<BandViolation>& violations) {
  nlohmann::json list = nlohmann::json::array();
  for (const Claim& c : claims) {
    nlohmann::json j;
    j["id"] = c.id;
    j["paper"] = c.paper;
    j["value"] = std::isfinite(c.value) ? nlohmann::json(c.value) : nlohmann::json();
    j["unit"] = c.unit;
    j["note"] = c.note;
    const auto it = bands.find(c.id);
    j["band"] = it != bands.end() ? BandJson(it->second.For(ctx.quick)) : nlohmann::json();
    j["in_band"] = it != bands.end() && it->second.For(ctx.quick).Contains(c.value);
    if (!c.per_seed.empty()) {
      j["per_seed"] = c.per_seed;
      j["range"] = {*std::min_element(c.per_seed.begin(), c.per_seed.end()),
                    *std::max_element(c.per_seed.begin(), c.per_seed.end())};
    }
    if (it != bands.end() && it->second.has_goal) {
      j["goal"] = BandJson(it->second.goal);
      j["meets_goal"] = it->second.goal.Contains(c.value);
    }
    list.push_back(j);
  }
  nlohmann::json viol = nlohmann::json::array();
  for (const BandViolation& v : violations) {
    viol.push_back({{"id", v.id},
                    {"value", std::isfinite(v.value) ? nlohmann::json(v.value) : nlohmann::json()},
                    {"band", v.has_band ? BandJson(v.band) : nlohmann::json()},
                    {"kind", ctx.quick ? "quick" : "full"},
                    {"reason", v.reason}});
  }
  nlohmann::json out;
  out["quick"] = ctx.quick;
  out["seed"] = ctx.seed;
  out["threads"] = ctx.threads;
  out["wall_seconds"] = wall;
  out["only"] = FLAGS_only;
  out["heldout_seeds"] = FLAGS_heldout_seeds;  // empty: the evaluation seeds
  // Relative to the source tree when inside it (results_full.json is committed).
  const std::string source = std::string(SOFTDOB_SOURCE_DIR) + "/";
  out["bands_file"] = FLAGS_bands.rfind(source, 0) == 0 ? FLAGS_bands.substr(source.size()) : FLAGS_bands;
  out["claims"] = list;
  out["violations"] = viol;
  return out;
}

// results.md: the claims' table with the band of the run's kind, then the violations.
std::string ResultsMarkdown(const Context& ctx, double wall, const std::vector<Claim>& claims,
                            const std::map<std::string, BandEntry>& bands,
                            const std::vector<BandViolation>& violations) {
  std::ostringstream md;
  md << "# softdob_reproduce results\n\n"
     << (ctx.quick ? "Quick run (10 per Monte Carlo)" : "Full run (100 per Monte Carlo)")
     << ", seed " << ctx.seed << ", " << ctx.threads << " threads; bands from " << FLAGS_bands
     << " (" << (ctx.quick ? "quick" : "full") << ").\n\n"
     << "| id | paper | value | band | in band | unit | note |\n|---|---|---|---|---|---|---|\n";
  for (const Claim& c : claims) {
    const auto it = bands.find(c.id);
    const bool has = it != bands.end();
    const bool in = has && it->second.For(ctx.quick).Contains(c.value);
    md << "| " << c.id << " | " << MarkdownCell(c.paper) << " | " << FormatValue(c.value) << " | "
       << (has ? FormatBand(it->second.For(ctx.quick)) : "none") << " | " << (in ? "yes" : "NO")
       << " | " << c.unit << " | " << MarkdownCell(c.note) << " |\n";
  }
  if (violations.empty()) {
    md << "\nEvery claim is inside its band.\n";
  } else {
    md << "\n## Band violations\n\n";
    for (const BandViolation& v : violations) {
      md << "- `" << v.id << "`: " << v.reason << " (value " << FormatValue(v.value) << ", band "
         << (v.has_band ? FormatBand(v.band) : "none") << ")\n";
    }
  }
  md << "\nWall time " << wall << " s.\n";
  return md.str();
}

// "1,2,3" -> {1, 2, 3}; throws InputError naming the flag on anything else.
std::vector<uint64_t> ParseSeeds(const std::string& text) {
  std::vector<uint64_t> seeds;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    uint64_t v = 0;
    try {
      v = std::stoull(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size()) {
      throw InputError("", 0, "--heldout_seeds", "expected comma-separated seeds, got '" + text + "'");
    }
    seeds.push_back(v);
  }
  return seeds;
}

// A results.json's run and claims (--rescore): the values, notes and per-seed values as
// the run wrote them; its bands are not read (the band file gives them anew). Throws
// InputError naming the file and the field.
std::vector<Claim> ReadResults(const std::string& path, Context* ctx, double* wall) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the results file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "", std::string("not JSON: ") + e.what());
  }
  std::vector<Claim> claims;
  std::string field = "quick";
  try {
    ctx->quick = j.at("quick").get<bool>();
    field = "seed";
    ctx->seed = j.at("seed").get<uint64_t>();
    field = "threads";
    ctx->threads = j.at("threads").get<int>();
    field = "wall_seconds";
    *wall = j.at("wall_seconds").get<double>();
    field = "only";
    FLAGS_only = j.at("only").get<std::string>();
    field = "heldout_seeds";
    FLAGS_heldout_seeds = j.value("heldout_seeds", std::string());
    for (size_t i = 0; i < j.at("claims").size(); ++i) {
      const nlohmann::json& c = j["claims"][i];
      field = "claims[" + std::to_string(i) + "]";
      Claim claim{c.at("id").get<std::string>(), c.at("paper").get<std::string>(),
                  c.at("value").is_null() ? std::nan("") : c.at("value").get<double>(),
                  c.at("unit").get<std::string>(), c.at("note").get<std::string>()};
      for (const nlohmann::json& v : c.value("per_seed", nlohmann::json::array())) {
        claim.per_seed.push_back(v.is_null() ? std::nan("") : v.get<double>());
      }
      claims.push_back(claim);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, field, std::string("expected softdob_reproduce's results.json: ") + e.what());
  }
  FLAGS_quick = ctx->quick;
  return claims;
}

int Run() {
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  // Read first: a malformed band file is bad input (exit 2) before minutes of running.
  const std::map<std::string, BandEntry> bands = ReadBandFile(FLAGS_bands);
  Context ctx;
  double wall = 0.0;
  std::vector<Claim> claims;
  if (!FLAGS_rescore.empty()) {
    claims = ReadResults(FLAGS_rescore, &ctx, &wall);
    EnsureWritableDir(FLAGS_out);
  } else {
    EnsureWritableDir(FLAGS_out);
    ctx.quick = FLAGS_quick;
    ctx.threads = FLAGS_threads > 0 ? FLAGS_threads
                                    : std::max(1u, std::thread::hardware_concurrency());
    ctx.seed = FLAGS_seed;
    ctx.out = FLAGS_out;
    ctx.heldout_seeds = ParseSeeds(FLAGS_heldout_seeds);
    const auto start = std::chrono::steady_clock::now();
    claims = RunGroups(ctx);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  // Stale entries only in a run of all groups: --only produces a subset of the ids.
  const std::vector<BandViolation> violations =
      CheckBands(claims, bands, ctx.quick, /*check_stale=*/FLAGS_only.empty());
  const std::filesystem::path dir(FLAGS_out);
  WriteFileAtomic((dir / "results.json").string(),
                  ResultsJson(ctx, wall, claims, bands, violations).dump(2) + "\n");
  WriteFileAtomic((dir / "results.md").string(),
                  ResultsMarkdown(ctx, wall, claims, bands, violations));
  std::cout << "softdob_reproduce: " << claims.size() << " claims in " << wall << " s"
            << (FLAGS_rescore.empty() ? "" : " (rescored from " + FLAGS_rescore + ")") << "; wrote "
            << (dir / "results.json").string() << ", results.md\n";
  const char* kind = ctx.quick ? "quick" : "full";
  for (const BandViolation& v : violations) {
    std::cerr << "softdob_reproduce: band violation: " << v.id << " = " << FormatValue(v.value)
              << ", band " << (v.has_band ? FormatBand(v.band) : "none") << " (" << kind
              << "): " << v.reason << "\n";
  }
  if (violations.empty()) return 0;
  std::cerr << "softdob_reproduce: " << violations.size() << " band violation(s) against "
            << FLAGS_bands << "\n";
  return 1;
}

}  // namespace
}  // namespace softdob::reproduce

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_reproduce",
      "Reproduce the paper's claims with the real code and check them against their bands.\n"
      "  softdob_reproduce --out=DIR [--quick] [--threads=N] [--seed=S] [--only=GROUP]\n"
      "                    [--heldout_seeds=S1,S2,..] [--bands=FILE]\n"
      "  softdob_reproduce --rescore=RESULTS.json --out=DIR [--bands=FILE]\n"
      "Writes DIR/results.json and DIR/results.md (one entry per claim: id, paper, value, "
      "unit, note, band, in_band; and the violations). Exit 1 when a claim is outside its "
      "band (or has none, or a band names an id the run did not produce); 2 for a malformed "
      "band file. Groups: detect, heldout, ident, observers, tuning, twin.",
      softdob::reproduce::Run);
}
