// softdob_inspect: evaluates a model at one configuration and prints JSON.
//
//   softdob_inspect --model=data/models/paper_simulation.yaml --q=0.01,0,0,0.02,0,0
//       [--qd=...] [--point=2:0.5]
//
// Keys: T_tip (4x4, row-major), segment_frames (S_0..S_n, each 4x4 row-major), B (nq x nq),
// G (nq), Cqd (nq; zero qd when --qd is absent), A (nq x nu), and with --point=SEG:S
// (SEG 1-based, S in [0, 1]) p (3, m) and Jv (3 x nq). Units SI.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "problems/dynamics.h"
#include "problems/errors.h"
#include "problems/internal/tool_main.h"
#include "problems/kinematics.h"
#include "problems/model_io.h"

DEFINE_string(model, "", "Model file (YAML, SI units).");
DEFINE_string(q, "", "Configuration, comma-separated, nq values [m].");
DEFINE_string(qd, "", "Velocity, comma-separated, nq values [m/s] (default 0).");
DEFINE_string(point, "", "Body point SEG:S, SEG in 1..n, S in [0, 1] (optional).");

namespace softdob {
namespace {

Eigen::VectorXd ParseVector(const std::string& text, const std::string& flag, int expected) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("", 0, flag, "not a number: '" + item + "'");
    }
    if (!std::isfinite(v.back())) throw InputError("", 0, flag, "non-finite value '" + item + "'");
  }
  if (static_cast<int>(v.size()) != expected) {
    throw InputError("", 0, flag, "expected " + std::to_string(expected) + " values, got " +
                                      std::to_string(v.size()));
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), expected);
}

nlohmann::json ToJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json VecJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json FrameJson(const Eigen::Matrix3d& R, const Eigen::Vector3d& o) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = o;
  return ToJson(T);
}

int Run() {
  if (FLAGS_model.empty()) throw InputError("", 0, "--model", "a model file is required");
  const Model model = ReadModelFile(FLAGS_model);
  const int nq = model.nq();
  if (FLAGS_q.empty()) throw InputError("", 0, "--q", "expected " + std::to_string(nq) + " values");
  const Eigen::VectorXd q = ParseVector(FLAGS_q, "--q", nq);
  const Eigen::VectorXd qd =
      FLAGS_qd.empty() ? Eigen::VectorXd::Zero(nq) : ParseVector(FLAGS_qd, "--qd", nq);
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  DynamicsTerms terms;
  CalcDynamicsTerms(model, q, qd, &terms);
  nlohmann::json j;
  j["model"] = model.name;
  j["T_tip"] = FrameJson(kin.R.back(), kin.o.back());
  nlohmann::json frames = nlohmann::json::array();
  for (size_t i = 0; i < kin.R.size(); ++i) frames.push_back(FrameJson(kin.R[i], kin.o[i]));
  j["segment_frames"] = frames;
  j["B"] = ToJson(terms.B);
  j["G"] = VecJson(terms.G);
  j["Cqd"] = VecJson(terms.Cqd);
  j["A"] = ToJson(terms.A);
  if (!FLAGS_point.empty()) {
    const auto colon = FLAGS_point.find(':');
    int seg = 0;
    double s = 0;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      seg = std::stoi(FLAGS_point.substr(0, colon));
      s = std::stod(FLAGS_point.substr(colon + 1));
    } catch (const std::exception&) {
      throw InputError("", 0, "--point", "expected SEG:S, e.g. 2:0.5, got '" + FLAGS_point + "'");
    }
    if (seg < 1 || seg > model.num_segments()) {
      throw InputError("", 0, "--point", "segment must be in 1.." +
                                             std::to_string(model.num_segments()));
    }
    if (!(s >= 0 && s <= 1)) throw InputError("", 0, "--point", "S must be in [0, 1]");
    Eigen::Matrix3Xd jv;
    const Eigen::Vector3d p = CalcBodyPoint(model, q, kin, seg - 1, s, &jv);
    j["p"] = VecJson(p);
    j["Jv"] = ToJson(jv);
  }
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_inspect",
      "Evaluate a PCC model at one configuration; prints JSON (T_tip, segment_frames, B, G, "
      "Cqd, A, and p, Jv for --point).\n  softdob_inspect --model=M.yaml --q=v1,v2,... "
      "[--qd=...] [--point=SEG:S]",
      softdob::Run);
}
