// softdob._core, identification/: softdob.identify, the model's parameters from
// contact-free logs (identification/identify.h) with softdob_identify's settings as
// keyword arguments (identify_settings.h); logs as files or (t, Q, U) arrays.
#include <cmath>

#include "identification/identify.h"
#include "identification/identify_settings.h"
#include "python/internal/bindings.h"

namespace softdob::python {
namespace {

// A log of arrays, checked as ReadIdentLog checks a file (finite, t strictly increasing,
// >= 10 samples, gaps up to max_gap).
IdentLog LogOfArrays(const py::handle& entry, int index, const Model& model, double max_gap) {
  const std::string name = "logs[" + std::to_string(index) + "]";
  LogArrays a = ToLogArrays(entry, name, "a path or (t, Q, U)", model);
  IdentLog log;
  log.name = name;
  log.t = std::move(a.t);
  log.q = std::move(a.q);
  log.u = std::move(a.u);
  if (log.samples() < 10) throw py::value_error(name + ": expected at least 10 samples");
  if (!log.t.allFinite() || !log.q.allFinite() || !log.u.allFinite()) {
    throw py::value_error(name + ": non-finite value");
  }
  for (int k = 1; k < log.samples(); ++k) {
    const double dt = log.t[k] - log.t[k - 1];
    if (!(dt > 0)) throw py::value_error(name + " t: not strictly increasing at row " + std::to_string(k));
    if (max_gap > 0 && dt > max_gap) {
      throw py::value_error(name + " t: a gap of " + std::to_string(dt) + " s at row " + std::to_string(k) +
                            " (max_gap)");
    }
  }
  return log;
}

py::list ParametersOf(const IdentificationResult& r) {
  py::list out;
  for (const ParameterEstimate& p : r.parameters) {
    py::dict d;
    d["name"] = p.name;
    d["unit"] = p.unit;
    d["initial"] = p.initial;
    d["value"] = p.value;
    d["std_error"] = p.std_error;
    d["std_error_sandwich"] = p.std_error_sandwich;
    d["identifiable"] = p.identifiable;
    d["inconsistent"] = p.inconsistent;
    out.append(d);
  }
  return out;
}

py::dict Identify(const Model& initial, const py::list& logs_in, const std::string& model_file,
                  const py::kwargs& kwargs) {
  IdentifySettings s;
  SetFieldsFromDict(IdentifySettingFields(), kwargs, &s);
  const IdentificationOptions options = IdentificationOptionsFromSettings(s, model_file);
  std::vector<IdentLog> logs;
  for (size_t i = 0; i < logs_in.size(); ++i) {
    const py::handle entry = logs_in[i];
    if (py::isinstance<py::str>(entry) || py::hasattr(entry, "__fspath__")) {
      logs.push_back(ReadIdentLog(PathOrString(entry), initial.nq(), initial.nu(), 10, s.max_gap));
    } else {
      logs.push_back(LogOfArrays(entry, static_cast<int>(i), initial, s.max_gap));
    }
  }
  if (logs.empty()) throw py::value_error("logs: no log given");
  IdentificationResult r;
  {
    py::gil_scoped_release release;
    r = softdob::Identify(initial, logs, options);
  }
  Warn(r.warnings);
  py::dict d;
  d["model"] = r.model;
  d["parameters"] = ParametersOf(r);
  d["warnings"] = r.warnings;
  d["summary_json"] = FormatSummaryJson(r, options);
  d["seconds"] = r.seconds;
  return d;
}

}  // namespace

void BindIdentification(py::module_& m) {
  m.def("_identify", &Identify, py::arg("model"), py::arg("logs"), py::arg("model_file") = "",
        "softdob_identify's job: dict model, parameters, warnings, summary_json, seconds.");
  m.def("identify_settings", [] { return FieldNames(IdentifySettingFields()); }, "The names of identify's keyword arguments (softdob_identify's flags).");
}

}  // namespace softdob::python
