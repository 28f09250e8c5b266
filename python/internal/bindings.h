#ifndef SOFTDOB_PYTHON_INTERNAL_BINDINGS_H_
#define SOFTDOB_PYTHON_INTERNAL_BINDINGS_H_

// The pieces of the softdob._core module (python/src/), one per library folder, and the
// helpers they share. Not installed.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>
#include <variant>
#include <vector>

#include "problems/errors.h"
#include "problems/robot_model.h"

namespace softdob::python {

namespace py = pybind11;

void BindProblems(py::module_& m);
void BindEstimation(py::module_& m);
void BindLearning(py::module_& m);
void BindIdentification(py::module_& m);

// A row-major (C order) float64 array of shape (rows, cols) as NumPy gives it (converted
// when it is another dtype or order).
using RowArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Checks that the array is a 2-D (rows x cols) matrix, or a 1-D one of `rows` values when
// cols = 1 (a vector of samples). Throws ValueError naming `what` when the shape differs
// (rows or cols < 0: any).
void CheckMatrixShape(const RowArray& a, const std::string& what, int rows, int cols);
// Checks that the array is 1-D with `size` values (size < 0: any); ValueError naming `what`.
void CheckVectorSize(const RowArray& a, const std::string& what, int size);
// The array as that matrix (CheckMatrixShape) or vector (CheckVectorSize), a copy.
Eigen::MatrixXd ToMatrix(const RowArray& a, const std::string& what, int rows, int cols);
Eigen::VectorXd ToVector(const RowArray& a, const std::string& what, int size);

// A log given as arrays (t, Q, U): t (N), Q (N x nq), U (N x nu) for the model.
struct LogArrays {
  Eigen::VectorXd t;
  Eigen::MatrixXd q, u;
};
// `arrays`: a sequence of three arrays; ValueError "WHAT: expected EXPECTED" when it is not,
// and naming "WHAT t", "WHAT Q" or "WHAT U" when a shape is wrong.
LogArrays ToLogArrays(const py::handle& arrays, const std::string& what, const std::string& expected,
                      const Model& model);

// A str, or an os.PathLike (pathlib.Path) as its path. Throws py::cast_error otherwise.
std::string PathOrString(const py::handle& value);

// The names of a settings table's fields (EstimatorSettingFields, IdentifySettingFields).
template <typename Field>
std::vector<std::string> FieldNames(const std::vector<Field>& fields) {
  std::vector<std::string> names;
  for (const Field& f : fields) names.push_back(f.name);
  return names;
}

// Sets the settings struct's fields from keyword arguments (or a dict) by name. Throws
// ValueError naming an unknown key (and the nearest names) or a value of the wrong type.
// *given (optional) gets the names that were set.
template <typename Settings, typename Field>
void SetFieldsFromDict(const std::vector<Field>& fields, const py::dict& values, Settings* s,
                       std::vector<std::string>* given = nullptr) {
  for (const auto& item : values) {
    const std::string key = py::str(item.first);
    const Field* field = nullptr;
    for (const Field& f : fields) {
      if (key == f.name) field = &f;
    }
    if (!field) {
      std::string names;
      for (const std::string& n : FieldNames(fields)) names += (names.empty() ? "" : ", ") + n;
      throw py::value_error("unknown setting '" + key + "' (settings: " + names + ")");
    }
    try {
      std::visit(
          [&](auto member) {
            using T = std::decay_t<decltype(s->*member)>;
            if constexpr (std::is_same_v<T, bool>) {
              if (!py::isinstance<py::bool_>(item.second)) throw py::cast_error("expected a bool");
            }
            if constexpr (std::is_same_v<T, std::string>) {
              s->*member = PathOrString(item.second);
            } else {
              s->*member = item.second.template cast<T>();
            }
          },
          field->member);
    } catch (const py::cast_error&) {
      throw py::value_error("setting '" + key + "': wrong type (" +
                            std::string(py::str(py::type::of(item.second).attr("__name__"))) + ")");
    }
    if (given) given->push_back(key);
  }
}

// Issues a Python RuntimeWarning per message (the CLI's warnings on stderr).
void Warn(const std::vector<std::string>& messages);

}  // namespace softdob::python

#endif  // SOFTDOB_PYTHON_INTERNAL_BINDINGS_H_
