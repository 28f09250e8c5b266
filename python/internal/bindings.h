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

// The array as a 2-D (rows x cols) matrix; a 1-D array is one column when cols = 1 (a
// vector of samples). Throws ValueError naming `what` when the shape differs (cols < 0: any).
Eigen::MatrixXd ToMatrix(const RowArray& a, const std::string& what, int rows, int cols);
// The array as a vector of `size` values (size < 0: any). Throws ValueError naming `what`.
Eigen::VectorXd ToVector(const RowArray& a, const std::string& what, int size);

// A str, or an os.PathLike (pathlib.Path) as its path. Throws py::cast_error otherwise.
std::string PathOrString(const py::handle& value);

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
      for (const Field& f : fields) names += (names.empty() ? "" : ", ") + std::string(f.name);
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
