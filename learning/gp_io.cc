#include "learning/gp_io.h"

#include <glog/logging.h>
#include <yaml-cpp/yaml.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

#include "learning/errors.h"

namespace softdob::learning {

namespace {

constexpr const char* kFormat = "softdob-gp";
constexpr int kVersion = 1;

void EmitMatrix(YAML::Emitter& out, const std::string& name, const Eigen::MatrixXd& m) {
  out << YAML::Key << name << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "rows" << YAML::Value << m.rows();
  out << YAML::Key << "cols" << YAML::Value << m.cols();
  out << YAML::Key << "data" << YAML::Value
      << YAML::Binary(reinterpret_cast<const unsigned char*>(m.data()),
                      static_cast<size_t>(m.size()) * sizeof(double));
  out << YAML::EndMap;
}

void EmitOptions(YAML::Emitter& out, const GpOptions& o) {
  out << YAML::Key << "kernel" << YAML::Value << KernelName(o.kernel);
  out << YAML::Key << "mean" << YAML::Value << MeanName(o.mean);
  out << YAML::Key << "num_inducing" << YAML::Value << o.num_inducing;
  out << YAML::Key << "inducing_seed" << YAML::Value << o.inducing_seed;
  out << YAML::Key << "jitter" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "initial_relative" << YAML::Value << o.jitter.initial_relative;
  out << YAML::Key << "growth" << YAML::Value << o.jitter.growth;
  out << YAML::Key << "max_tries" << YAML::Value << o.jitter.max_tries;
  out << YAML::EndMap;
  out << YAML::Key << "fit" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "restarts" << YAML::Value << o.fit.restarts;
  out << YAML::Key << "seed" << YAML::Value << o.fit.seed;
  out << YAML::Key << "restart_spread" << YAML::Value << o.fit.restart_spread;
  out << YAML::Key << "max_iterations" << YAML::Value << o.fit.max_iterations;
  out << YAML::Key << "function_tolerance" << YAML::Value << o.fit.function_tolerance;
  out << YAML::Key << "gradient_tolerance" << YAML::Value << o.fit.gradient_tolerance;
  out << YAML::Key << "parameter_tolerance" << YAML::Value << o.fit.parameter_tolerance;
  out << YAML::Key << "bound_penalty" << YAML::Value << o.fit.bound_penalty;
  out << YAML::Key << "num_threads" << YAML::Value << o.fit.num_threads;
  out << YAML::EndMap;
}

void EmitHyperparameters(YAML::Emitter& out, const Hyperparameters& h) {
  out << YAML::Key << "log_signal_variance" << YAML::Value << h.log_signal_variance;
  out << YAML::Key << "log_length_scales" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index d = 0; d < h.log_length_scales.size(); ++d) out << h.log_length_scales[d];
  out << YAML::EndSeq;
  out << YAML::Key << "log_noise_variance" << YAML::Value << h.log_noise_variance;
}

// Reading: every failure becomes DataError("FILE: FIELD: message").
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw DataError(path_ + ": " + field + ": " + message);
  }
  YAML::Node Child(const YAML::Node& node, const std::string& key, const std::string& where) const {
    if (!node.IsMap() || !node[key]) Fail(where + key, "missing");
    return node[key];
  }
  template <typename T>
  T Get(const YAML::Node& node, const std::string& key, const std::string& where) const {
    const YAML::Node child = Child(node, key, where);
    try {
      return child.as<T>();
    } catch (const YAML::Exception& e) {
      Fail(where + key, std::string("cannot read value: ") + e.what());
    }
  }
  Eigen::MatrixXd Matrix(const YAML::Node& node, const std::string& key, const std::string& where,
                         Eigen::Index rows, Eigen::Index cols) const {
    const YAML::Node m = Child(node, key, where);
    const auto r = Get<Eigen::Index>(m, "rows", where + key + ".");
    const auto c = Get<Eigen::Index>(m, "cols", where + key + ".");
    if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols) || r < 0 || c < 0) {
      std::ostringstream msg;
      msg << "expected " << rows << " x " << cols << ", got " << r << " x " << c;
      Fail(where + key, msg.str());
    }
    if (r > 0 && c > std::numeric_limits<Eigen::Index>::max() / 8 / r) {
      Fail(where + key, "matrix too large: " + std::to_string(r) + " x " + std::to_string(c));
    }
    // Validate the base64 text before decoding: yaml-cpp 0.7's DecodeBase64 indexes its
    // table with the raw char and reads out of bounds on bytes >= 128 (found by
    // tests/fuzz/fuzz_gp_model).
    const YAML::Node data = Child(m, "data", where + key + ".");
    if (!data.IsScalar()) Fail(where + key + ".data", "expected base64 text");
    for (const char ch : data.Scalar()) {
      const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                      (ch >= '0' && ch <= '9') || ch == '+' || ch == '/' || ch == '=' ||
                      ch == ' ' || ch == '\n' || ch == '\r' || ch == '\t';
      if (!ok) Fail(where + key + ".data", "not base64 (invalid character)");
    }
    const std::vector<unsigned char> bin = YAML::DecodeBase64(data.Scalar());
    if (bin.size() != static_cast<size_t>(r * c) * sizeof(double)) {
      Fail(where + key + ".data", "expected " + std::to_string(r * c * sizeof(double)) + " bytes, got " +
                                      std::to_string(bin.size()));
    }
    Eigen::MatrixXd out(r, c);
    if (bin.size() > 0) std::memcpy(out.data(), bin.data(), bin.size());
    return out;
  }
  Eigen::VectorXd Vector(const YAML::Node& node, const std::string& key, const std::string& where,
                         Eigen::Index size) const {
    return Matrix(node, key, where, size, 1).col(0);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

GpOptions ReadOptions(const Reader& rd, const YAML::Node& root) {
  GpOptions o;
  const auto kernel = ParseKernelType(rd.Get<std::string>(root, "kernel", ""));
  if (!kernel) rd.Fail("kernel", "expected se or matern52");
  o.kernel = *kernel;
  const auto mean = ParseMeanType(rd.Get<std::string>(root, "mean", ""));
  if (!mean) rd.Fail("mean", "expected zero, constant or linear");
  o.mean = *mean;
  o.num_inducing = rd.Get<int>(root, "num_inducing", "");
  o.inducing_seed = rd.Get<uint64_t>(root, "inducing_seed", "");
  const YAML::Node j = rd.Child(root, "jitter", "");
  o.jitter.initial_relative = rd.Get<double>(j, "initial_relative", "jitter.");
  o.jitter.growth = rd.Get<double>(j, "growth", "jitter.");
  o.jitter.max_tries = rd.Get<int>(j, "max_tries", "jitter.");
  const YAML::Node f = rd.Child(root, "fit", "");
  o.fit.restarts = rd.Get<int>(f, "restarts", "fit.");
  o.fit.seed = rd.Get<uint64_t>(f, "seed", "fit.");
  o.fit.restart_spread = rd.Get<double>(f, "restart_spread", "fit.");
  o.fit.max_iterations = rd.Get<int>(f, "max_iterations", "fit.");
  o.fit.function_tolerance = rd.Get<double>(f, "function_tolerance", "fit.");
  o.fit.gradient_tolerance = rd.Get<double>(f, "gradient_tolerance", "fit.");
  o.fit.parameter_tolerance = rd.Get<double>(f, "parameter_tolerance", "fit.");
  o.fit.bound_penalty = rd.Get<double>(f, "bound_penalty", "fit.");
  o.fit.num_threads = rd.Get<int>(f, "num_threads", "fit.");
  std::string error;
  if (!o.IsValid(&error)) rd.Fail("options", error);
  return o;
}

Hyperparameters ReadHyperparameters(const Reader& rd, const YAML::Node& node, const std::string& where,
                                    int p) {
  Hyperparameters h;
  h.log_signal_variance = rd.Get<double>(node, "log_signal_variance", where);
  const auto l = rd.Get<std::vector<double>>(node, "log_length_scales", where);
  if (static_cast<int>(l.size()) != p) {
    rd.Fail(where + "log_length_scales",
            "expected " + std::to_string(p) + " values, got " + std::to_string(l.size()));
  }
  h.log_length_scales = Eigen::Map<const Eigen::VectorXd>(l.data(), p);
  h.log_noise_variance = rd.Get<double>(node, "log_noise_variance", where);
  return h;
}

// The optional `input` map (gp_io.h): kind a non-empty string, scale p finite values.
GpInputRecord ReadInputRecord(const Reader& rd, const YAML::Node& root, int p) {
  GpInputRecord record;
  if (!root["input"]) return record;
  const YAML::Node node = rd.Child(root, "input", "");
  record.kind = rd.Get<std::string>(node, "kind", "input.");
  if (record.kind.empty()) rd.Fail("input.kind", "empty");
  record.scale = rd.Get<std::vector<double>>(node, "scale", "input.");
  if (static_cast<int>(record.scale.size()) != p) {
    rd.Fail("input.scale", "expected " + std::to_string(p) + " values (input_dim), got " +
                               std::to_string(record.scale.size()));
  }
  for (size_t d = 0; d < record.scale.size(); ++d) {
    if (!std::isfinite(record.scale[d]) || record.scale[d] <= 0.0) {
      rd.Fail("input.scale[" + std::to_string(d) + "]", "expected a positive finite value");
    }
  }
  return record;
}

}  // namespace

void SaveGp(const MultiOutputGp& gp, const std::string& path, const GpInputRecord& input) {
  CHECK(gp.conditioned()) << "SaveGp of a model that was never fitted";
  CHECK(!input.recorded() || static_cast<int>(input.scale.size()) == gp.input_dim())
      << "input record: " << input.scale.size() << " scales for input dimension " << gp.input_dim();
  static_assert(std::endian::native == std::endian::little, "model files are little-endian");
  const int p = gp.input_dim();
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "version" << YAML::Value << kVersion;
  out << YAML::Key << "byte_order" << YAML::Value << "little";
  out << YAML::Key << "kind" << YAML::Value << (gp.is_sparse() ? "sparse" : "exact");
  out << YAML::Key << "input_dim" << YAML::Value << p;
  out << YAML::Key << "output_dim" << YAML::Value << gp.output_dim();
  out << YAML::Key << "num_samples" << YAML::Value << gp.num_samples();
  EmitOptions(out, gp.options());
  if (input.recorded()) {
    out << YAML::Key << "input" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "kind" << YAML::Value << input.kind;
    out << YAML::Key << "scale" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double v : input.scale) out << v;
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::Key << "outputs" << YAML::Value << YAML::BeginSeq;
  for (int j = 0; j < gp.output_dim(); ++j) {
    out << YAML::BeginMap;
    if (gp.is_sparse()) {
      const SparseGp::State s = gp.sparse_output(j).GetState();
      EmitHyperparameters(out, s.hyperparameters);
      out << YAML::Key << "log_marginal_likelihood" << YAML::Value << s.log_marginal_likelihood;
      out << YAML::Key << "jitter" << YAML::Value << s.jitter;
      out << YAML::Key << "yty" << YAML::Value << s.yty;
      out << YAML::Key << "trace_q" << YAML::Value << s.trace_q;
      EmitMatrix(out, "Zt", s.Zt);
      EmitMatrix(out, "Xt", s.Xt);
      EmitMatrix(out, "y", s.y);
      EmitMatrix(out, "Lm", s.Lm);
      EmitMatrix(out, "LB", s.LB);
      EmitMatrix(out, "C", s.C);
      EmitMatrix(out, "AH", s.AH);
      EmitMatrix(out, "Ay", s.Ay);
      EmitMatrix(out, "Hty", s.Hty);
      EmitMatrix(out, "HtH", s.HtH);
      EmitMatrix(out, "w", s.w);
      EmitMatrix(out, "beta", s.beta);
    } else {
      const ExactGp::State s = gp.exact_output(j).GetState();
      EmitHyperparameters(out, s.hyperparameters);
      out << YAML::Key << "log_marginal_likelihood" << YAML::Value << s.log_marginal_likelihood;
      out << YAML::Key << "jitter" << YAML::Value << s.jitter;
      EmitMatrix(out, "Xt", s.Xt);
      EmitMatrix(out, "y", s.y);
      EmitMatrix(out, "L", s.L);
      EmitMatrix(out, "alpha", s.alpha);
      EmitMatrix(out, "beta", s.beta);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  if (!out.good()) throw DataError(path + ": YAML emitter error: " + out.GetLastError());

  // Temporary file in the same folder, then rename: no half-written model on failure.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    if (!file) throw DataError(path + ": cannot open for writing");
    file << out.c_str() << "\n";
    file.close();
    if (!file) {
      std::remove(tmp.c_str());
      throw DataError(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw DataError(path + ": cannot rename the temporary file into place");
  }
}

MultiOutputGp LoadGp(const std::string& path, int expected_input_dim, int expected_output_dim,
                     GpInputRecord* input) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw DataError(path + ": cannot open model file");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw DataError(path + ": read failed");
  return ParseGp(text.str(), path, expected_input_dim, expected_output_dim, input);
}

MultiOutputGp ParseGp(const std::string& text, const std::string& path, int expected_input_dim,
                      int expected_output_dim, GpInputRecord* input) {
  const Reader rd(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw DataError(path + ": not a YAML model file: " + e.what());
  }
  if (!root.IsMap()) rd.Fail("format", "not a softdob-gp model file");
  if (rd.Get<std::string>(root, "format", "") != kFormat) rd.Fail("format", std::string("expected ") + kFormat);
  const int version = rd.Get<int>(root, "version", "");
  if (version != kVersion) rd.Fail("version", "expected " + std::to_string(kVersion) + ", got " + std::to_string(version));
  if (rd.Get<std::string>(root, "byte_order", "") != "little") rd.Fail("byte_order", "expected little");
  const int p = rd.Get<int>(root, "input_dim", "");
  const int r = rd.Get<int>(root, "output_dim", "");
  const int n = rd.Get<int>(root, "num_samples", "");
  if (p < 1) rd.Fail("input_dim", "expected >= 1");
  if (r < 1) rd.Fail("output_dim", "expected >= 1");
  if (n < 1) rd.Fail("num_samples", "expected >= 1");
  if (expected_input_dim >= 0 && p != expected_input_dim) {
    rd.Fail("input_dim", "model saved for input dimension " + std::to_string(p) + ", expected " +
                             std::to_string(expected_input_dim));
  }
  if (expected_output_dim >= 0 && r != expected_output_dim) {
    rd.Fail("output_dim", "model saved for output dimension " + std::to_string(r) + ", expected " +
                              std::to_string(expected_output_dim));
  }
  const GpOptions options = ReadOptions(rd, root);
  const GpInputRecord record = ReadInputRecord(rd, root, p);
  if (input != nullptr) *input = record;
  const std::string kind = rd.Get<std::string>(root, "kind", "");
  if (kind != "exact" && kind != "sparse") rd.Fail("kind", "expected exact or sparse");
  if ((kind == "sparse") != (options.num_inducing > 0)) rd.Fail("kind", "does not match num_inducing");
  const YAML::Node outputs = rd.Child(root, "outputs", "");
  if (!outputs.IsSequence() || static_cast<int>(outputs.size()) != r) {
    rd.Fail("outputs", "expected a list of " + std::to_string(r) + " outputs");
  }
  const int q = NumBasis(options.mean, p);
  std::vector<ExactGp> exact;
  std::vector<SparseGp> sparse;
  try {
    for (int j = 0; j < r; ++j) {
      const YAML::Node o = outputs[j];
      const std::string where = "outputs[" + std::to_string(j) + "].";
      if (kind == "sparse") {
        SparseGp::State s;
        s.options = {options.kernel, options.mean, options.jitter};
        s.hyperparameters = ReadHyperparameters(rd, o, where, p);
        s.log_marginal_likelihood = rd.Get<double>(o, "log_marginal_likelihood", where);
        s.jitter = rd.Get<double>(o, "jitter", where);
        s.yty = rd.Get<double>(o, "yty", where);
        s.trace_q = rd.Get<double>(o, "trace_q", where);
        s.Zt = rd.Matrix(o, "Zt", where, p, -1);
        const Eigen::Index m = s.Zt.cols();
        s.Xt = rd.Matrix(o, "Xt", where, p, n);
        s.y = rd.Vector(o, "y", where, n);
        s.Lm = rd.Matrix(o, "Lm", where, m, m);
        s.LB = rd.Matrix(o, "LB", where, m, m);
        s.C = rd.Matrix(o, "C", where, m, m);
        s.AH = rd.Matrix(o, "AH", where, m, q);
        s.Ay = rd.Vector(o, "Ay", where, m);
        s.Hty = rd.Vector(o, "Hty", where, q);
        s.HtH = rd.Matrix(o, "HtH", where, q, q);
        s.w = rd.Vector(o, "w", where, m);
        s.beta = rd.Vector(o, "beta", where, q);
        sparse.push_back(SparseGp::FromState(s));
      } else {
        ExactGp::State s;
        s.options = {options.kernel, options.mean, options.jitter};
        s.hyperparameters = ReadHyperparameters(rd, o, where, p);
        s.log_marginal_likelihood = rd.Get<double>(o, "log_marginal_likelihood", where);
        s.jitter = rd.Get<double>(o, "jitter", where);
        s.Xt = rd.Matrix(o, "Xt", where, p, n);
        s.y = rd.Vector(o, "y", where, n);
        s.L = rd.Matrix(o, "L", where, n, n);
        s.alpha = rd.Vector(o, "alpha", where, n);
        s.beta = rd.Vector(o, "beta", where, q);
        exact.push_back(ExactGp::FromState(s));
      }
    }
    return MultiOutputGp::FromOutputs(options, std::move(exact), std::move(sparse));
  } catch (const DataError& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw DataError(path + ": " + what);
  }
}

}  // namespace softdob::learning
