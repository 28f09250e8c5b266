// softdob._core, problems/: Model (file, kinematics, dynamics, frames -> q), logs, CSV and
// the motion-capture import of softdob_frames (ImportMocap).
#include "problems/csv_table.h"
#include "problems/dynamics.h"
#include "problems/kinematics.h"
#include "problems/mocap_import.h"
#include "problems/model_io.h"
#include "problems/motion_log.h"
#include "python/internal/bindings.h"

namespace softdob::python {
namespace {

Model LoadModel(const std::filesystem::path& file) {
  const std::string path = file.string();
  Model model = ReadModelFile(path);
  if (const std::string e = ValidateModel(model); !e.empty()) throw InputError(path, 0, "", e);
  return model;
}

// Position and Jacobians of a body point (segment 0-based, s in [0, 1]).
py::tuple BodyPoint(const Model& model, const RowArray& q_in, int segment, double s) {
  const Eigen::VectorXd q = ToVector(q_in, "q", model.nq());
  if (segment < 0 || segment >= model.num_segments()) {
    throw py::value_error("segment: expected 0.." + std::to_string(model.num_segments() - 1) +
                          " (0-based), got " + std::to_string(segment));
  }
  if (!(s >= 0.0 && s <= 1.0)) throw py::value_error("s: expected a fraction in [0, 1]");
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Matrix3X<double> Jv, Jw;
  const Eigen::Vector3d p = CalcBodyPoint(model, q, kin, segment, s, &Jv, &Jw);
  return py::make_tuple(p, Eigen::MatrixXd(Jv), Eigen::MatrixXd(Jw));
}

// The segment frames S_0..S_n: R (n+1, 3, 3) and o (n+1, 3).
py::tuple Frames(const Model& model, const RowArray& q_in) {
  const Eigen::VectorXd q = ToVector(q_in, "q", model.nq());
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  const py::ssize_t n = static_cast<py::ssize_t>(kin.R.size());
  py::array_t<double> R({n, py::ssize_t{3}, py::ssize_t{3}}), o({n, py::ssize_t{3}});
  auto r = R.mutable_unchecked<3>();
  auto p = o.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      p(i, a) = kin.o[i](a);
      for (int b = 0; b < 3; ++b) r(i, a, b) = kin.R[i](a, b);
    }
  }
  return py::make_tuple(R, o);
}

py::dict Dynamics(const Model& model, const RowArray& q_in, const RowArray& qd_in) {
  const Eigen::VectorXd q = ToVector(q_in, "q", model.nq()), qd = ToVector(qd_in, "qd", model.nq());
  DynamicsTerms t;
  CalcDynamicsTerms(model, q, qd, &t);
  Eigen::VectorXd elastic(model.nq());
  CalcElasticForces(model, q, &elastic);
  py::dict d;
  d["B"] = t.B;
  d["Cqd"] = t.Cqd;
  d["G"] = t.G;
  d["A"] = t.A;
  d["elastic"] = elastic;
  d["damping"] = Eigen::VectorXd(model.damping * qd);
  return d;
}

// q from one sample of n + 1 world poses: quaternions (w, x, y, z) and positions [m].
py::dict FitFrames(const Model& model, const RowArray& quat_in, const RowArray& pos_in) {
  const int b = model.num_segments() + 1;
  const Eigen::MatrixXd quat = ToMatrix(quat_in, "quaternions (w, x, y, z)", b, 4);
  const Eigen::MatrixXd pos = ToMatrix(pos_in, "positions", b, 3);
  std::vector<RigidPose> bodies(b);
  for (int k = 0; k < b; ++k) {
    const Eigen::Quaterniond r(quat(k, 0), quat(k, 1), quat(k, 2), quat(k, 3));
    if (!pos.row(k).allFinite() || !quat.row(k).allFinite() ||
        std::abs(r.norm() - 1.0) > kMaxQuaternionNormError) {
      throw py::value_error("body " + std::to_string(k) + ": expected a finite unit quaternion and position");
    }
    bodies[k].rotation = r.normalized();
    bodies[k].position = pos.row(k).transpose();
  }
  const FrameFit fit = FitFrameSet(model, bodies);
  py::dict d;
  d["q"] = fit.q;
  d["residual"] = fit.residual;
  d["position_error"] = fit.position_error;
  d["rotation_error"] = fit.rotation_error;
  d["twist"] = fit.twist;
  return d;
}

py::dict ReadLog(const Model& model, const std::filesystem::path& path, double max_gap) {
  MotionLogOptions o;
  o.max_gap = max_gap;
  o.model_name = model.name;
  MotionLog log;
  {
    py::gil_scoped_release release;
    log = ReadMotionLog(path.string(), model.nq(), model.nu(), o);
  }
  py::dict d;
  d["t"] = log.t;
  d["q"] = log.q;
  d["u"] = log.u;
  d["columns"] = log.table.columns;
  d["table"] = log.table.data;
  return d;
}

py::dict ReadMocap(const Model& model, const std::string& input, const std::string& format,
                   const std::string& rigid_bodies, const std::string& inputs, double time_offset,
                   double max_interp, const std::string& calibrate, const RowArray& calibration_q) {
  MocapImportSettings s{input, format, rigid_bodies, inputs, time_offset, max_interp, calibrate,
                        calibration_q.size() == 0 ? Eigen::VectorXd()
                                                  : ToVector(calibration_q, "calibration_q", model.nq())};
  MocapImport f;
  {
    py::gil_scoped_release release;
    f = ImportMocap(model, s);
  }
  const int nq = model.nq();
  py::dict d;
  d["t"] = Eigen::VectorXd(f.log.col(0));
  d["q"] = Eigen::MatrixXd(f.log.middleCols(1, nq));
  d["u"] = Eigen::MatrixXd(f.log.rightCols(f.nu));
  d["columns"] = f.LogColumns(model);
  d["log"] = f.log;
  d["fit_columns"] = f.FitColumns(model);
  d["fit"] = f.fit;
  d["frames_read"] = f.gaps.read;
  d["interpolated"] = f.gaps.interpolated;
  d["dropped"] = f.gaps.dropped;
  d["outside_inputs"] = f.outside_inputs;
  return d;
}

void WriteCsvFile(const std::filesystem::path& path, const std::vector<std::string>& columns, const RowArray& table) {
  const Eigen::MatrixXd data = ToMatrix(table, "table", -1, static_cast<int>(columns.size()));
  py::gil_scoped_release release;
  WriteCsv(path.string(), columns, data);
}

void BindModel(py::module_& m) {
  py::class_<Model>(m, "Model", "A PCC soft robot's model (problems/robot_model.h), SI units.")
      .def_static("load", &LoadModel, py::arg("path"), "Reads and validates a model file (YAML).")
      .def("save", [](const Model& model, const std::filesystem::path& path) { WriteModelFile(path.string(), model); },
           py::arg("path"))
      .def_readonly("name", &Model::name)
      .def_property_readonly("nq", &Model::nq)
      .def_property_readonly("nu", &Model::nu)
      .def_property_readonly("num_segments", &Model::num_segments)
      .def_property_readonly("input_model", [](const Model& model) { return InputModelName(model.input_model); })
      .def_property_readonly("stiffness", [](const Model& model) { return model.stiffness; })
      .def_property_readonly("damping", [](const Model& model) { return model.damping; })
      .def_property_readonly("masses", [](const Model& model) {
        std::vector<double> v;
        for (const Segment& s : model.segments) v.push_back(s.mass);
        return v;
      })
      .def_property_readonly("rest_lengths", [](const Model& model) {
        std::vector<double> v;
        for (const Segment& s : model.segments) v.push_back(s.rest_length);
        return v;
      })
      .def("body_point", &BodyPoint, py::arg("q"), py::arg("segment"), py::arg("s") = 1.0,
           "(p [m], Jv (3 x nq), Jw (3 x nq)) of the point at fraction s of segment (0-based).")
      .def("frames", &Frames, py::arg("q"), "(R (n+1, 3, 3), o (n+1, 3) [m]): frames S_0..S_n in S_0.")
      .def("dynamics", &Dynamics, py::arg("q"), py::arg("qd"),
           "Eq. (1)'s terms at (q, qd): B, Cqd, G, A, elastic (K q + stiffening), damping (D qd).")
      .def("forward_dynamics",
           [](const Model& model, const RowArray& q, const RowArray& qd, const RowArray& u,
              const RowArray& tau_ext) {
             return CalcForwardDynamics(model, ToVector(q, "q", model.nq()), ToVector(qd, "qd", model.nq()),
                                        ToVector(u, "u", model.nu()), ToVector(tau_ext, "tau_ext", model.nq()));
           },
           py::arg("q"), py::arg("qd"), py::arg("u"), py::arg("tau_ext"))
      .def("fit_frames", &FitFrames, py::arg("quaternions"), py::arg("positions"),
           "q from one sample of n + 1 world poses (base, segment 1..n tips): quaternions (n+1, 4) "
           "as (w, x, y, z), positions (n+1, 3) [m] (mocap_import.h FitFrameSet).");
}

}  // namespace

void BindProblems(py::module_& m) {
  BindModel(m);
  m.def("read_log", &ReadLog, py::arg("model"), py::arg("path"), py::arg("max_gap") = 1.0,
        "A log (t, q0.., u0.., extra columns) for the model: dict t, q, u, columns, table.");
  m.def("read_mocap", &ReadMocap, py::arg("model"), py::arg("input"), py::arg("format") = "motive",
        py::arg("rigid_bodies") = "", py::arg("inputs") = "", py::arg("time_offset") = 0.0,
        py::arg("max_interp") = 0.0, py::arg("calibrate") = "",
        py::arg("calibration_q") = RowArray(py::ssize_t{0}),
        "softdob_frames' import (ImportMocap): dict t, q, u, columns, log, fit_columns, fit and counts.");
  m.def("write_csv", &WriteCsvFile, py::arg("path"), py::arg("columns"), py::arg("table"),
        "Writes a CSV as the CLIs do (full precision, atomically).");
}

}  // namespace softdob::python
