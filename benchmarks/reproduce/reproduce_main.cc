// softdob_reproduce: runs the paper's experiments with the real code and writes one entry
// per claim to DIR/results.json and DIR/results.md.
//
//   softdob_reproduce --out=out/reproduce          (full: 100 runs per Monte Carlo)
//   softdob_reproduce --out=out/reproduce --quick  (10 runs per Monte Carlo)
//
// Claim groups register themselves (claims.h); results are deterministic for a seed,
// whatever the thread count.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "benchmarks/reproduce/claims.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/tool_main.h"

DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_bool(quick, false, "10 runs per Monte Carlo instead of 100.");
DEFINE_int32(threads, 0, "Worker threads (0: all cores).");
DEFINE_uint64(seed, 1, "Seed of the Monte Carlo draws.");
DEFINE_string(only, "", "Run only the claim group with this name (default: all).");

namespace softdob::reproduce {
namespace {

std::string MarkdownCell(std::string s) {
  for (size_t p = s.find('|'); p != std::string::npos; p = s.find('|', p + 2)) s.replace(p, 1, "\\|");
  return s;
}

int Run() {
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  EnsureWritableDir(FLAGS_out);
  Context ctx;
  ctx.quick = FLAGS_quick;
  ctx.threads = FLAGS_threads > 0 ? FLAGS_threads
                                  : std::max(1u, std::thread::hardware_concurrency());
  ctx.seed = FLAGS_seed;
  ctx.out = FLAGS_out;
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json claims = nlohmann::json::array();
  std::ostringstream md;
  md << "# softdob_reproduce results\n\n"
     << (ctx.quick ? "Quick run (10 per Monte Carlo)" : "Full run (100 per Monte Carlo)")
     << ", seed " << ctx.seed << ", " << ctx.threads << " threads.\n\n"
     << "| id | paper | value | unit | note |\n|---|---|---|---|---|\n";
  for (const ClaimGroup& g : RegisteredGroups()) {
    if (!FLAGS_only.empty() && g.name != FLAGS_only) continue;
    const auto t0 = std::chrono::steady_clock::now();
    std::cerr << "softdob_reproduce: running " << g.name << "...\n";
    for (const Claim& c : g.run(ctx)) {
      nlohmann::json j;
      j["id"] = c.id;
      j["paper"] = c.paper;
      j["value"] = std::isfinite(c.value) ? nlohmann::json(c.value) : nlohmann::json();
      j["unit"] = c.unit;
      j["note"] = c.note;
      claims.push_back(j);
      char v[64];
      std::snprintf(v, sizeof(v), "%.4g", c.value);
      md << "| " << c.id << " | " << MarkdownCell(c.paper) << " | " << v << " | " << c.unit
         << " | " << MarkdownCell(c.note) << " |\n";
    }
    std::cerr << "softdob_reproduce: " << g.name << " done in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json out;
  out["quick"] = ctx.quick;
  out["seed"] = ctx.seed;
  out["threads"] = ctx.threads;
  out["wall_seconds"] = wall;
  out["claims"] = claims;
  const std::filesystem::path dir(FLAGS_out);
  WriteFileAtomic((dir / "results.json").string(), out.dump(2) + "\n");
  md << "\nWall time " << wall << " s.\n";
  WriteFileAtomic((dir / "results.md").string(), md.str());
  std::cout << "softdob_reproduce: " << claims.size() << " claims in " << wall << " s; wrote "
            << (dir / "results.json").string() << ", results.md\n";
  return 0;
}

}  // namespace
}  // namespace softdob::reproduce

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_reproduce",
      "Reproduce the paper's claims with the real code.\n"
      "  softdob_reproduce --out=DIR [--quick] [--threads=N] [--seed=S] [--only=GROUP]\n"
      "Writes DIR/results.json and DIR/results.md (one entry per claim: id, paper, value, "
      "unit, note). Groups: detect, observers, tuning, twin.",
      softdob::reproduce::Run);
}
