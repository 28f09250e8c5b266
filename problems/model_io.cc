#include "problems/model_io.h"

#include <glog/logging.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <fstream>
#include <set>
#include <sstream>

#include "problems/csv_table.h"
#include "problems/dynamics.h"
#include "problems/errors.h"

namespace softdob {
namespace {

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& msg) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(file_, line, field, msg);
  }

  YAML::Node Required(const YAML::Node& parent, const std::string& key,
                      const std::string& path) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined() || n.IsNull()) Fail(parent, path, "required field is missing");
    return n;
  }

  double Number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail(n, field, "expected a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) Fail(n, field, "must be finite, got " + n.Scalar());
      return v;
    } catch (const YAML::Exception&) {
      Fail(n, field, "expected a number, got '" + n.Scalar() + "'");
    }
  }

  bool Bool(const YAML::Node& n, const std::string& field) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(n, field, "expected true or false, got '" + n.Scalar() + "'");
    }
  }

  std::vector<double> Numbers(const YAML::Node& n, const std::string& field,
                              int expected) const {
    if (!n.IsSequence()) Fail(n, field, "expected a list of numbers");
    if (expected >= 0 && static_cast<int>(n.size()) != expected) {
      Fail(n, field, "expected " + std::to_string(expected) + " values, got " +
                         std::to_string(n.size()));
    }
    std::vector<double> v;
    for (size_t i = 0; i < n.size(); ++i) {
      v.push_back(Number(n[i], field + "[" + std::to_string(i) + "]"));
    }
    return v;
  }

  void WarnUnknown(const YAML::Node& map, const std::set<std::string>& known,
                   const std::string& where) const {
    if (!map.IsMap()) return;
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!known.count(key)) {
        LOG(WARNING) << file_ << ":" << kv.first.Mark().line + 1 << ": " << where << key
                     << ": unknown key ignored";
      }
    }
  }

  // {scalar: k} | {diagonal: [..]} | {matrix: [[..], ..]}
  Eigen::MatrixXd Matrix(const YAML::Node& n, const std::string& field, int nq) const {
    if (!n.IsMap()) Fail(n, field, "expected {scalar: v}, {diagonal: [..]} or {matrix: [[..]]}");
    WarnUnknown(n, {"scalar", "diagonal", "matrix"}, field + ".");
    if (n["scalar"]) {
      return Number(n["scalar"], field + ".scalar") * Eigen::MatrixXd::Identity(nq, nq);
    }
    if (n["diagonal"]) {
      const std::vector<double> d = Numbers(n["diagonal"], field + ".diagonal", nq);
      return Eigen::Map<const Eigen::VectorXd>(d.data(), nq).asDiagonal();
    }
    if (n["matrix"]) {
      const YAML::Node rows = n["matrix"];
      if (!rows.IsSequence() || static_cast<int>(rows.size()) != nq) {
        Fail(rows, field + ".matrix", "expected " + std::to_string(nq) + " rows, got " +
                                          std::to_string(rows.IsSequence() ? rows.size() : 0));
      }
      Eigen::MatrixXd m(nq, nq);
      for (int r = 0; r < nq; ++r) {
        const std::vector<double> row =
            Numbers(rows[r], field + ".matrix[" + std::to_string(r) + "]", nq);
        for (int c = 0; c < nq; ++c) m(r, c) = row[c];
      }
      return m;
    }
    Fail(n, field, "expected one of scalar, diagonal, matrix");
  }

  Model Parse(const YAML::Node& root) const {
    if (!root.IsMap()) Fail(root, "", "expected a YAML map at the top level");
    WarnUnknown(root, {"name", "segments", "stiffness", "damping", "gravity", "actuation",
                       "quadrature_points", "units", "identification", "twin", "evaluation"},
                "");
    Model m;
    m.name = root["name"] ? root["name"].as<std::string>() : std::string("unnamed");
    const YAML::Node segs = Required(root, "segments", "segments");
    if (!segs.IsSequence() || segs.size() == 0) Fail(segs, "segments", "expected a non-empty list");
    constexpr size_t kMaxSegments = 256;
    if (segs.size() > kMaxSegments) {
      Fail(segs, "segments", "expected at most " + std::to_string(kMaxSegments) + " segments, got " +
                                 std::to_string(segs.size()));
    }
    for (size_t i = 0; i < segs.size(); ++i) {
      const std::string f = "segments[" + std::to_string(i) + "]";
      const YAML::Node s = segs[i];
      if (!s.IsMap()) Fail(s, f, "expected a map with rest_length, radius, mass");
      WarnUnknown(s, {"rest_length", "radius", "mass", "elongation", "stiffening"}, f + ".");
      Segment seg;
      seg.rest_length = Number(Required(s, "rest_length", f + ".rest_length"), f + ".rest_length");
      seg.radius = Number(Required(s, "radius", f + ".radius"), f + ".radius");
      seg.mass = Number(Required(s, "mass", f + ".mass"), f + ".mass");
      seg.elongation = s["elongation"] ? Bool(s["elongation"], f + ".elongation") : false;
      seg.stiffening = s["stiffening"] ? Number(s["stiffening"], f + ".stiffening") : 0.0;
      if (seg.stiffening < 0) Fail(s["stiffening"], f + ".stiffening", "must be non-negative");
      if (seg.rest_length <= 0) Fail(s["rest_length"], f + ".rest_length", "must be positive");
      if (seg.radius <= 0) Fail(s["radius"], f + ".radius", "must be positive");
      if (seg.mass <= 0) Fail(s["mass"], f + ".mass", "must be positive");
      m.segments.push_back(seg);
    }
    const int nq = m.nq();
    m.stiffness = Matrix(Required(root, "stiffness", "stiffness"), "stiffness", nq);
    m.damping = Matrix(Required(root, "damping", "damping"), "damping", nq);
    if (root["gravity"]) {
      const std::vector<double> g = Numbers(root["gravity"], "gravity", 3);
      m.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
    }
    const YAML::Node act = Required(root, "actuation", "actuation");
    WarnUnknown(act, {"model", "moment_slope", "gains"}, "actuation.");
    const YAML::Node kind = Required(act, "model", "actuation.model");
    const std::string k = kind.as<std::string>();
    if (k == "paired_torques") {
      m.input_model = InputModel::kPairedTorques;
    } else if (k == "chambers") {
      m.input_model = InputModel::kChambers;
      m.chamber_moment_slope =
          Number(Required(act, "moment_slope", "actuation.moment_slope"), "actuation.moment_slope");
      if (m.chamber_moment_slope <= 0) {
        Fail(act["moment_slope"], "actuation.moment_slope", "must be positive");
      }
      m.chamber_gain = act["gains"] ? Numbers(act["gains"], "actuation.gains", m.nu())
                                    : std::vector<double>(m.nu(), 1.0);
    } else {
      Fail(kind, "actuation.model", "expected paired_torques or chambers, got '" + k + "'");
    }
    if (root["quadrature_points"]) {
      const double p = Number(root["quadrature_points"], "quadrature_points");
      if (p < 1 || p > 64 || p != std::floor(p)) {
        Fail(root["quadrature_points"], "quadrature_points", "expected an integer in 1..64");
      }
      GaussLegendre01(static_cast<int>(p), &m.quad_nodes, &m.quad_weights);
    } else {
      ChooseQuadrature(&m);
    }
    const std::string err = ValidateModel(m);
    if (!err.empty()) {
      const std::string field = err.substr(0, err.find(':'));
      const YAML::Node at = root[field.substr(0, field.find('.'))];
      throw InputError(file_, at.IsDefined() ? at.Mark().line + 1 : 0, field,
                       err.substr(err.find(':') + 2));
    }
    return m;
  }

 private:
  std::string file_;
};

// Shortest text that reads back to the same double (0.1, not 0.10000000000000001).
std::string Num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

void EmitMatrix(YAML::Emitter& out, const Eigen::MatrixXd& m) {
  out << YAML::BeginMap;
  const bool diagonal = m.isDiagonal(0.0);
  if (diagonal) {
    out << YAML::Key << "diagonal" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < m.rows(); ++i) out << Num(m(i, i));
    out << YAML::EndSeq;
  } else {
    out << YAML::Key << "matrix" << YAML::Value << YAML::BeginSeq;
    for (int r = 0; r < m.rows(); ++r) {
      out << YAML::Flow << YAML::BeginSeq;
      for (int c = 0; c < m.cols(); ++c) out << Num(m(r, c));
      out << YAML::EndSeq;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
}

}  // namespace

Model ParseModel(const std::string& yaml, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw InputError(name, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  try {
    return Parser(name).Parse(root);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line + 1, "", std::string("malformed model: ") + e.what());
  }
}

Model ReadModelFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open model file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseModel(ss.str(), path);
}

std::string FormatModel(const Model& m) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << m.name;
  out << YAML::Key << "units" << YAML::Value << "SI (m, kg, s, N, Pa)";
  out << YAML::Key << "segments" << YAML::Value << YAML::BeginSeq;
  for (const Segment& s : m.segments) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "rest_length" << YAML::Value
        << Num(s.rest_length) << YAML::Key << "radius" << YAML::Value << Num(s.radius)
        << YAML::Key << "mass" << YAML::Value << Num(s.mass) << YAML::Key << "elongation"
        << YAML::Value << s.elongation;
    if (s.stiffening != 0) out << YAML::Key << "stiffening" << YAML::Value << Num(s.stiffening);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "stiffness" << YAML::Value;
  EmitMatrix(out, m.stiffness);
  out << YAML::Key << "damping" << YAML::Value;
  EmitMatrix(out, m.damping);
  out << YAML::Key << "gravity" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << Num(m.gravity[0]) << Num(m.gravity[1]) << Num(m.gravity[2]) << YAML::EndSeq;
  out << YAML::Key << "actuation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "model" << YAML::Value << InputModelName(m.input_model);
  if (m.input_model == InputModel::kChambers) {
    out << YAML::Key << "moment_slope" << YAML::Value << Num(m.chamber_moment_slope);
    out << YAML::Key << "gains" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double g : m.chamber_gain) out << Num(g);
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
  out << YAML::Key << "quadrature_points" << YAML::Value
      << static_cast<int>(m.quad_nodes.size());
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void WriteModelFile(const std::string& path, const Model& model) {
  WriteFileAtomic(path, FormatModel(model));
}

}  // namespace softdob
