// softdob._core, estimation/: the online Estimator (estimator.h) with softdob_estimate's
// settings as keyword arguments (estimator_settings.h), per sample (update) and over whole
// arrays (run), and the covariance calibration.
#include <chrono>

#include "estimation/estimator.h"
#include "estimation/estimator_io.h"
#include "estimation/estimator_settings.h"
#include "estimation/sensitivity.h"
#include "estimation/internal/estimate_report.h"
#include "python/internal/bindings.h"

namespace softdob::python {
namespace {

// One sample's output, copied out of the estimator (EstimatorOutput points into it).
struct UpdateResult {
  double t = 0;
  std::string status;
  Eigen::VectorXd tau_hat, qhat;
  double gamma = 0;
  Eigen::MatrixXd forces;    // points x 3 [N]
  Eigen::VectorXd residual;  // points [N]
  Eigen::VectorXi rank;      // points
  bool has_covariance = false;
  Eigen::MatrixXd tau_cov;   // nq x nq [N^2]
  std::vector<Eigen::Matrix3d> force_cov;  // per point [N^2]
  Eigen::MatrixXd points;    // points x 3: the body points' positions [m]
  double statistic = 0;
  bool above_on = false, in_contact = false, event_declared = false, event_ended = false;
  int closed_event = -1;
};

// The Python Estimator: the C++ one, the settings it was made from and the row layout.
class PyEstimator {
 public:
  PyEstimator(const Model& model, const py::dict& kwargs) : model_(model) {
    py::dict rest;
    std::string calibration_log, covariance;
    py::object calibration = py::none();
    for (const auto& item : kwargs) {
      const std::string key = py::str(item.first);
      if (key == "calibration_log" || key == "covariance") {
        try {
          (key == "covariance" ? covariance : calibration_log) = PathOrString(item.second);
        } catch (const py::cast_error&) {
          throw py::value_error("setting '" + key + "': expected a path");
        }
      } else if (key == "calibration") {
        calibration = py::reinterpret_borrow<py::object>(item.second);
      } else {
        rest[item.first] = item.second;
      }
    }
    std::vector<std::string> given;
    SetFieldsFromDict(EstimatorSettingFields(), rest, &settings_, &given);
    settings_.given.insert(given.begin(), given.end());
    int sources = !calibration_log.empty() + !covariance.empty() + !calibration.is_none();
    if (sources > 1) throw py::value_error("give one of calibration_log, calibration and covariance");
    std::vector<std::string> warnings;
    options_ = EstimatorOptionsFromSettings(settings_, model_, &warnings);
    if (!covariance.empty()) options_.covariance = ReadCovarianceFile(covariance, model_.nq());
    if (!calibration_log.empty()) Calibrate(ReadEstimatorLog(calibration_log, model_, settings_), &warnings);
    if (!calibration.is_none()) Calibrate(LogOfArrays(calibration), &warnings);
    calibration_source_ = !calibration_log.empty() ? calibration_log : !calibration.is_none() ? "calibration" : "";
    ApplyChangeCalibration(settings_, &options_, &warnings);
    Warn(warnings);
    est_ = std::make_unique<Estimator>(model_, options_);
    layout_ = std::make_unique<EstimateCsvLayout>(*est_);
    q_.resize(model_.nq());
    u_.resize(model_.nu());
  }

  UpdateResult Update(double t, const RowArray& q, const RowArray& u) {
    CheckVectorSize(q, "q", model_.nq());
    CheckVectorSize(u, "u", model_.nu());
    std::copy(q.data(), q.data() + model_.nq(), q_.data());
    std::copy(u.data(), u.data() + model_.nu(), u_.data());
    return Result(est_->Update(t, q_, u_));
  }

  // The log (t: N, Q: N x nq, U: N x nu) through the estimator: estimate.csv's columns and rows.
  py::dict Run(const RowArray& t_in, const RowArray& q_in, const RowArray& u_in, bool finish) {
    const Eigen::VectorXd t = ToVector(t_in, "t", -1);
    const int rows = static_cast<int>(t.size());
    CheckMatrixShape(q_in, "Q", rows, model_.nq());
    CheckMatrixShape(u_in, "U", rows, model_.nu());
    // Row-major views of the NumPy arrays and of the table: one sample's q, u and estimate.csv
    // row are contiguous (no copy in, one copy out).
    const Eigen::Map<const RowMatrix> Q(q_in.data(), rows, model_.nq());
    const Eigen::Map<const RowMatrix> U(u_in.data(), rows, model_.nu());
    RowMatrix table(rows, layout_->columns().size());
    int64_t rejected = 0;
    {
      py::gil_scoped_release release;
      for (int k = 0; k < rows; ++k) {
        q_ = Q.row(k).transpose();
        u_ = U.row(k).transpose();
        const EstimatorOutput& out = est_->Update(t[k], q_, u_);
        rejected += out.status != UpdateStatus::kOk;
        layout_->Fill(out, table.row(k).data());
      }
      if (finish) est_->Finish();
    }
    py::dict d;
    d["columns"] = layout_->columns();
    d["table"] = py::cast(std::move(table));
    d["rejected"] = rejected;
    return d;
  }

  // The run's events as events.csv has them.
  py::dict Events() const {
    py::dict d;
    d["columns"] = EventTableColumns(options_.localise);
    d["table"] = EventTable(est_->events(), options_.localise);
    return d;
  }

  // The events as dicts (events.csv's columns; segment 1-based as there).
  py::list EventsList() const {
    const std::vector<std::string> cols = EventTableColumns(options_.localise);
    const Eigen::MatrixXd table = EventTable(est_->events(), options_.localise);
    py::list out;
    for (int i = 0; i < table.rows(); ++i) {
      py::dict d;
      for (size_t c = 0; c < cols.size(); ++c) d[py::str(cols[c])] = table(i, c);
      out.append(d);
    }
    return out;
  }

  // posterior.csv and localisation_history.csv of the events so far (estimator_io.h).
  // The sensitivity map (sensitivity.h) at posture q and gain gamma (default: gamma0).
  py::dict Sensitivity(const RowArray& q, double gamma, double within, double probability, int cells) const {
    CheckVectorSize(q, "q", model_.nq());
    if (cells < 1) throw py::value_error("cells must be >= 1");
    const double g = gamma > 0.0 ? gamma : options_.gamma0;
    Eigen::MatrixXd Q(1, model_.nq());
    std::copy(q.data(), q.data() + model_.nq(), Q.data());
    py::dict d;
    d["columns"] = SensitivityColumns();
    d["table"] = SensitivityTable(*est_, Eigen::VectorXd::Zero(1), Q, Eigen::VectorXd::Constant(1, g), 1.0, within,
                                  probability, cells);
    return d;
  }
  py::dict Posterior() const {
    py::dict d;
    d["columns"] = PosteriorTableColumns();
    d["table"] = PosteriorTable(est_->events());
    return d;
  }
  py::dict LocalisationHistory() const {
    py::dict d;
    d["columns"] = LocalisationHistoryColumns();
    d["table"] = LocalisationHistoryTable(est_->events());
    return d;
  }

  // summary.json's calibration block (JSON text), or None without a calibration.
  py::object CalibrationSummary() const {
    if (calibration_source_.empty()) return py::none();
    return py::cast(CalibrationJson(calibration_, calibration_source_).dump(2));
  }

  // Median seconds per sample of the C++ loop softdob_estimate runs (Update, then the
  // estimate.csv row) over (t, Q, U), `repeats` passes (each from a Reset): the peer of
  // Python's update and run in benchmarks/python/binding_benchmark.py.
  double TimeUpdateLoop(const RowArray& t_in, const RowArray& q_in, const RowArray& u_in, int repeats) {
    const Eigen::VectorXd t = ToVector(t_in, "t", -1);
    const Eigen::MatrixXd Q = ToMatrix(q_in, "Q", t.size(), model_.nq());
    const Eigen::MatrixXd U = ToMatrix(u_in, "U", t.size(), model_.nu());
    py::gil_scoped_release release;
    std::vector<double> seconds;
    Eigen::VectorXd qk(model_.nq()), uk(model_.nu());
    Eigen::Matrix<double, 1, Eigen::Dynamic> row(layout_->columns().size());
    for (int r = 0; r < repeats; ++r) {
      est_->Reset();
      const auto start = std::chrono::steady_clock::now();
      for (int k = 0; k < t.size(); ++k) {
        qk = Q.row(k).transpose();
        uk = U.row(k).transpose();
        layout_->Fill(est_->Update(t[k], qk, uk), row.data());
      }
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / t.size());
    }
    std::sort(seconds.begin(), seconds.end());
    return seconds[seconds.size() / 2];
  }

  Estimator& estimator() { return *est_; }
  const EstimatorOptions& options() const { return options_; }
  const EstimateCsvLayout& layout() const { return *layout_; }

 private:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  MotionLog LogOfArrays(const py::object& arrays) const {
    LogArrays a = ToLogArrays(arrays, "calibration", "(t, Q, U)", model_);
    MotionLog log;
    log.t = std::move(a.t);
    log.q = std::move(a.q);
    log.u = std::move(a.u);
    log.table.path = "calibration";
    return log;
  }

  void Calibrate(const MotionLog& log, std::vector<std::string>* warnings) {
    py::gil_scoped_release release;
    calibration_ = CalibrateCovarianceFromLog(model_, options_, log, settings_, warnings);
    options_.covariance = calibration_.model;
  }

  UpdateResult Result(const EstimatorOutput& out) const {
    UpdateResult r;
    r.t = out.t;
    r.status = UpdateStatusName(out.status);
    r.tau_hat = out.estimate->tau_hat;
    r.qhat = out.estimate->qhat;
    r.gamma = out.estimate->gamma;
    const int points = static_cast<int>(out.forces.size());
    r.forces.resize(points, 3);
    r.residual.resize(points);
    r.rank.resize(points);
    r.points.resize(points, 3);
    for (int i = 0; i < points; ++i) {
      r.forces.row(i) = out.forces[i].force.transpose();
      r.points.row(i) = out.forces[i].point.transpose();
      r.residual[i] = out.forces[i].residual_norm;
      r.rank[i] = out.forces[i].rank;
    }
    r.has_covariance = out.has_covariance;
    if (out.has_covariance) {
      r.tau_cov = out.tau_cov;
      r.force_cov = out.force_cov;
    }
    r.statistic = out.detection.statistic;
    r.above_on = out.detection.above_on;
    r.in_contact = out.detection.in_contact;
    r.event_declared = out.detection.event_declared;
    r.event_ended = out.detection.event_ended;
    r.closed_event = out.closed_event;
    return r;
  }

  Model model_;
  EstimatorSettings settings_;
  EstimatorOptions options_;
  CovarianceCalibration calibration_;
  std::string calibration_source_;  // the calibration log's path, "calibration" (arrays) or ""
  std::unique_ptr<Estimator> est_;
  std::unique_ptr<EstimateCsvLayout> layout_;
  Eigen::VectorXd q_, u_;
};

void BindUpdateResult(py::module_& m) {
  py::class_<UpdateResult>(m, "UpdateResult", "One sample's estimate (Estimator.update).")
      .def_readonly("t", &UpdateResult::t)
      .def_readonly("status", &UpdateResult::status)
      .def_readonly("tau_hat", &UpdateResult::tau_hat)
      .def_readonly("qhat", &UpdateResult::qhat)
      .def_readonly("gamma", &UpdateResult::gamma)
      .def_readonly("forces", &UpdateResult::forces, "f_hat per body point (points x 3) [N]")
      .def_readonly("points", &UpdateResult::points, "the body points' positions (points x 3) [m]")
      .def_readonly("force_residual", &UpdateResult::residual)
      .def_readonly("force_rank", &UpdateResult::rank)
      .def_property_readonly("tau_cov", [](const UpdateResult& r) -> py::object {
        return r.has_covariance ? py::cast(r.tau_cov) : py::none();
      })
      .def_property_readonly("force_cov", [](const UpdateResult& r) -> py::object {
        if (!r.has_covariance) return py::none();
        py::array_t<double> a({static_cast<py::ssize_t>(r.force_cov.size()), py::ssize_t{3}, py::ssize_t{3}});
        auto v = a.mutable_unchecked<3>();
        for (size_t i = 0; i < r.force_cov.size(); ++i) {
          for (int j = 0; j < 3; ++j) {
            for (int k = 0; k < 3; ++k) v(i, j, k) = r.force_cov[i](j, k);
          }
        }
        return a;
      }, "Cov(f_hat) per point (points x 3 x 3) [N^2], None without a covariance model")
      .def_readonly("statistic", &UpdateResult::statistic)
      .def_readonly("above_on", &UpdateResult::above_on)
      .def_readonly("in_contact", &UpdateResult::in_contact)
      .def_readonly("event_declared", &UpdateResult::event_declared)
      .def_readonly("event_ended", &UpdateResult::event_ended)
      .def_readonly("closed_event", &UpdateResult::closed_event);
}

}  // namespace

void BindEstimation(py::module_& m) {
  BindUpdateResult(m);
  py::class_<PyEstimator>(m, "Estimator",
                          "The online estimator (estimation/estimator.h). Keyword arguments: "
                          "softdob_estimate's flags by name (observer, gamma0, gp, point, ...), "
                          "and calibration_log=PATH, calibration=(t, Q, U) or covariance=PATH.")
      .def(py::init([](const Model& model, const py::kwargs& kwargs) {
             return std::make_unique<PyEstimator>(model, kwargs);
           }),
           py::arg("model"))
      .def("update", &PyEstimator::Update, py::arg("t"), py::arg("q"), py::arg("u"))
      .def("run", &PyEstimator::Run, py::arg("t"), py::arg("Q"), py::arg("U"), py::arg("finish") = true,
           "Every row through update (GIL released): dict columns, table (estimate.csv's), rejected.")
      .def("finish", [](PyEstimator& e) { return e.estimator().Finish(); })
      .def("reset", [](PyEstimator& e) { e.estimator().Reset(); })
      .def("events", &PyEstimator::Events, "dict columns, table: events.csv's.")
      .def("events_list", &PyEstimator::EventsList, "The events as dicts of events.csv's columns.")
      .def("posterior", &PyEstimator::Posterior,
           "dict columns, table: posterior.csv's (each localised event's posterior cells, credible set).")
      .def("sensitivity", &PyEstimator::Sensitivity, py::arg("q"), py::arg("gamma") = 0.0, py::arg("within") = 0.8,
           py::arg("probability") = 0.95, py::arg("cells") = 20,
           "dict columns, table: the sensitivity map at posture q (softdob_estimate --sensitivity's rows, t = 0): "
           "the smallest normal force [N] the change test detects with `probability` within `within` s at rest.")
      .def("localisation_history", &PyEstimator::LocalisationHistory,
           "dict columns, table: localisation_history.csv's (provisional, refined, final localisations).")
      .def_property_readonly("calibration_summary_json", &PyEstimator::CalibrationSummary,
                             "summary.json's calibration block (holds, windows, terms), or None.")
      .def_property_readonly("columns", [](const PyEstimator& e) { return e.layout().columns(); })
      .def_property_readonly("has_detection", [](PyEstimator& e) { return e.estimator().detector() != nullptr; })
      .def_property_readonly("description", [](PyEstimator& e) { return e.estimator().DescribeObserver(); })
      .def_property_readonly("covariance_json", [](const PyEstimator& e) -> py::object {
        return e.options().covariance ? py::cast(FormatCovarianceJson(*e.options().covariance)) : py::none();
      })
      .def("_time_update_loop", &PyEstimator::TimeUpdateLoop, py::arg("t"), py::arg("Q"), py::arg("U"),
           py::arg("repeats") = 5);
  m.def("estimator_settings", [] { return FieldNames(EstimatorSettingFields()); }, "The names of the Estimator's keyword arguments (softdob_estimate's flags).");
}

}  // namespace softdob::python
