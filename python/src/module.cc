// softdob._core: the C++ library for Python (issue 23). The package softdob
// (python/softdob/__init__.py) re-exports it; docs/python.md is the manual.
//
// Conventions of every binding here:
//  - NumPy in and out: arrays are converted once per call (float64, C order), never per
//    element from Python; results are new arrays (copies), so they stay valid after the
//    next call.
//  - Bad input is a Python exception: softdob's InputError (file, line, field, as the CLIs
//    print it) and learning's DataError become ValueError, NumericalError ArithmeticError;
//    sizes are checked here before the library's CHECKs (which would abort the interpreter).
//  - Long calls (Estimator.run, GP.fit and batch predict, identify, read_mocap) release the
//    GIL.
#include <glog/logging.h>

#include "learning/errors.h"
#include "python/internal/bindings.h"

namespace softdob::python {

void CheckMatrixShape(const RowArray& a, const std::string& what, int rows, int cols) {
  if (a.ndim() == 1 && cols == 1) {
    if (rows >= 0 && a.shape(0) != rows) {
      throw py::value_error(what + ": expected " + std::to_string(rows) + " values, got " +
                            std::to_string(a.shape(0)));
    }
    return;
  }
  if (a.ndim() != 2) {
    throw py::value_error(what + ": expected a 2-D array, got " + std::to_string(a.ndim()) + "-D");
  }
  if ((rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    throw py::value_error(what + ": expected shape (" + (rows >= 0 ? std::to_string(rows) : "N") + ", " +
                          (cols >= 0 ? std::to_string(cols) : "M") + "), got (" +
                          std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) + ")");
  }
}

void CheckVectorSize(const RowArray& a, const std::string& what, int size) {
  if (a.ndim() != 1) {
    throw py::value_error(what + ": expected a 1-D array, got " + std::to_string(a.ndim()) + "-D");
  }
  if (size >= 0 && a.shape(0) != size) {
    throw py::value_error(what + ": expected " + std::to_string(size) + " values, got " +
                          std::to_string(a.shape(0)));
  }
}

Eigen::MatrixXd ToMatrix(const RowArray& a, const std::string& what, int rows, int cols) {
  CheckMatrixShape(a, what, rows, cols);
  const py::ssize_t c = a.ndim() == 1 ? 1 : a.shape(1);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(a.data(), a.shape(0), c);
}

Eigen::VectorXd ToVector(const RowArray& a, const std::string& what, int size) {
  CheckVectorSize(a, what, size);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

LogArrays ToLogArrays(const py::handle& arrays, const std::string& what, const std::string& expected,
                      const Model& model) {
  if (!py::isinstance<py::sequence>(arrays) || py::len(arrays) != 3) {
    throw py::value_error(what + ": expected " + expected);
  }
  const py::sequence tqu = arrays.cast<py::sequence>();
  LogArrays log;
  log.t = ToVector(tqu[0].cast<RowArray>(), what + " t", -1);
  log.q = ToMatrix(tqu[1].cast<RowArray>(), what + " Q", log.t.size(), model.nq());
  log.u = ToMatrix(tqu[2].cast<RowArray>(), what + " U", log.t.size(), model.nu());
  return log;
}

std::string PathOrString(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::hasattr(value, "__fspath__")) return py::module_::import("os").attr("fspath")(value).cast<std::string>();
  throw py::cast_error("expected a str or a path");
}

void Warn(const std::vector<std::string>& messages) {
  for (const std::string& w : messages) {
    if (PyErr_WarnEx(PyExc_RuntimeWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  }
}

}  // namespace softdob::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "softdob: disturbance observers for soft robots (the C++ library; see softdob/__init__.py)";
  if (!google::IsGoogleLoggingInitialized()) {
    google::InitGoogleLogging("softdob");
    FLAGS_logtostderr = true;
    FLAGS_minloglevel = google::GLOG_WARNING;  // the library's warnings, not Ceres' INFO lines
  }
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const softdob::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const softdob::learning::DataError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const softdob::learning::NumericalError& e) {
      PyErr_SetString(PyExc_ArithmeticError, e.what());
    }
  });
  softdob::python::BindProblems(m);
  softdob::python::BindEstimation(m);
  softdob::python::BindLearning(m);
  softdob::python::BindIdentification(m);
}
