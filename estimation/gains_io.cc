#include "estimation/gains_io.h"

#include <yaml-cpp/yaml.h>

#include <glog/logging.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "problems/csv_table.h"
#include "problems/errors.h"

namespace softdob {
namespace {

class GainsParser {
 public:
  explicit GainsParser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& msg) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(file_, line, field, msg);
  }

  double Number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail(n, field, "expected a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, field, "expected a number, got '" + n.Scalar() + "'");
    }
  }

  bool Bool(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail(n, field, "expected true or false");
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(n, field, "expected true or false, got '" + n.Scalar() + "'");
    }
  }

  void CheckKeys(const YAML::Node& map, const std::set<std::string>& known,
                 const std::string& where) const {
    for (const auto& kv : map) {
      // A key must be a plain name: yaml-cpp's as<std::string>() throws on a map or
      // sequence used as a key ("{a: 1}: 10"), which escaped as a crash (fuzz_gains).
      if (!kv.first.IsScalar()) Fail(kv.first, where, "a key must be a plain name");
      const std::string key = kv.first.Scalar();
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(kv.first, where + key, "unknown key (known: " + list + ")");
      }
    }
  }

  // Reads map[key] into *x if present, checking x >= lo (strict when `strict`).
  void Optional(const YAML::Node& map, const std::string& key, const std::string& prefix,
                double lo, bool strict, double* x) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) return;
    const double v = Number(n, prefix + key);
    if (!std::isfinite(v) || (strict ? !(v > lo) : !(v >= lo))) {
      Fail(n, prefix + key,
           std::string("must be ") + (strict ? "> " : ">= ") + std::to_string(lo) +
               " and finite, got " + n.Scalar());
    }
    *x = v;
  }

  // A section {enabled: bool, ...}: returns enabled (false when the section is missing).
  YAML::Node Section(const YAML::Node& root, const std::string& key,
                     const std::set<std::string>& known, bool* enabled) const {
    YAML::Node s = root[key];
    *enabled = false;
    if (!s.IsDefined()) return s;
    if (!s.IsMap()) Fail(s, key, "expected a map {enabled: true|false, ...}");
    CheckKeys(s, known, key + ".");
    const YAML::Node e = s["enabled"];
    if (!e.IsDefined()) Fail(s, key + ".enabled", "required field is missing");
    *enabled = Bool(e, key + ".enabled");
    return s;
  }

  GainScheduleParams Parse(const YAML::Node& root) const {
    if (!root.IsMap()) Fail(root, "", "expected a YAML map at the top level");
    CheckKeys(root,
              {"gamma0", "pole", "desensitize", "dynamic_force", "quiet_input", "motion_boost"},
              "");
    GainScheduleParams p;
    if (!root["gamma0"].IsDefined()) Fail(root, "gamma0", "required field is missing");
    Optional(root, "gamma0", "", 0.0, true, &p.gamma0);
    Optional(root, "pole", "", 0.0, true, &p.pole);
    // (Separate nodes: assigning a YAML::Node writes into the tree.)
    const YAML::Node des = Section(root, "desensitize", {"enabled", "weight"}, &p.desensitize);
    if (des.IsDefined()) Optional(des, "weight", "desensitize.", 0.0, false, &p.weight);
    const YAML::Node dyn =
        Section(root, "dynamic_force", {"enabled", "force_scale"}, &p.dynamic_force);
    if (dyn.IsDefined()) {
      Optional(dyn, "force_scale", "dynamic_force.", 0.0, true, &p.force_scale);
    }
    const YAML::Node quiet = Section(
        root, "quiet_input", {"enabled", "input_pole", "input_scale", "raise"}, &p.quiet_input);
    if (quiet.IsDefined()) {
      Optional(quiet, "input_pole", "quiet_input.", 0.0, true, &p.input_pole);
      Optional(quiet, "input_scale", "quiet_input.", 0.0, true, &p.input_scale);
      Optional(quiet, "raise", "quiet_input.", 0.0, false, &p.raise);
    }
    const YAML::Node move = Section(root, "motion_boost", {"enabled", "velocity_scale", "boost"},
                                    &p.motion_boost);
    if (move.IsDefined()) {
      Optional(move, "velocity_scale", "motion_boost.", 0.0, true, &p.velocity_scale);
      Optional(move, "boost", "motion_boost.", 0.0, false, &p.boost);
    }
    std::string error;
    CHECK(p.IsValid(&error)) << error;  // every field was range-checked above
    return p;
  }

 private:
  std::string file_;
};

}  // namespace

GainScheduleParams ParseGains(const std::string& yaml, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw InputError(name, e.mark.line + 1, "", "YAML syntax: " + e.msg);
  }
  return GainsParser(name).Parse(root);
}

GainScheduleParams ReadGainsFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the gains file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseGains(ss.str(), path);
}

std::string FormatGains(const GainScheduleParams& p) {
  std::string error;
  CHECK(p.IsValid(&error)) << error;
  std::ostringstream s;
  s.precision(17);
  s << "# softdob gains file (estimation/gains_io.h); SI units.\n"
    << "# " << p.Describe() << "\n"
    << "gamma0: " << p.gamma0 << "    # 1/s\n"
    << "pole: " << p.pole << "    # 1/s\n"
    << "desensitize: {enabled: " << (p.desensitize ? "true" : "false")
    << ", weight: " << p.weight << "}    # s^2/m\n"
    << "dynamic_force: {enabled: " << (p.dynamic_force ? "true" : "false")
    << ", force_scale: " << p.force_scale << "}    # N\n"
    << "quiet_input: {enabled: " << (p.quiet_input ? "true" : "false")
    << ", input_pole: " << p.input_pole << ", input_scale: " << p.input_scale
    << ", raise: " << p.raise << "}    # 1/s, units of u, 1\n"
    << "motion_boost: {enabled: " << (p.motion_boost ? "true" : "false")
    << ", velocity_scale: " << p.velocity_scale << ", boost: " << p.boost
    << "}    # m/s, 1 (uses quiet_input's input_pole and input_scale)\n";
  return s.str();
}

void WriteGainsFile(const std::string& path, const GainScheduleParams& params) {
  WriteFileAtomic(path, FormatGains(params));
}

}  // namespace softdob
