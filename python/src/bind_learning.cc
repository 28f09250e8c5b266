// softdob._core, learning/: the multi-output GP (learning/multi_output_gp.h): fit, predict
// (one input or many, GIL released), append, refit, save and load (gp_io.h).
#include <chrono>

#include "learning/errors.h"
#include "learning/gp_io.h"
#include "learning/multi_output_gp.h"
#include "learning/predict_workspace.h"
#include "python/internal/bindings.h"

namespace softdob::python {
namespace {

using learning::MultiOutputGp;

// A GP with its prediction workspace (one per Python object; the GIL serialises calls).
struct PyGp {
  explicit PyGp(MultiOutputGp g) : gp(std::move(g)) {}
  MultiOutputGp gp;
  learning::PredictWorkspace ws;
  Eigen::VectorXd x, mean, var;
};

learning::GpOptions OptionsOf(const std::string& kernel, const std::string& mean, int num_inducing,
                              int restarts, uint64_t seed, int threads) {
  learning::GpOptions o;
  const auto k = learning::ParseKernelType(kernel);
  if (!k) throw py::value_error("kernel: expected se or matern52, got '" + kernel + "'");
  const auto mt = learning::ParseMeanType(mean);
  if (!mt) throw py::value_error("mean: expected zero, constant or linear, got '" + mean + "'");
  o.kernel = *k;
  o.mean = *mt;
  o.num_inducing = num_inducing;
  o.fit.restarts = restarts;
  o.fit.seed = seed;
  o.fit.num_threads = threads;
  if (std::string e; !o.IsValid(&e)) throw py::value_error(e);
  return o;
}

py::dict SummaryOf(const learning::MultiOutputFitSummary& s) {
  py::dict d;
  d["success"] = s.success();
  d["seconds"] = s.seconds;
  d["report"] = s.BriefReport();
  return d;
}

void CheckConditioned(const PyGp& g) {
  if (!g.gp.conditioned()) throw py::value_error("the GP has no data: fit it or load one first");
}

// Mean and variance at one input (p,) -> (r,), (r,), or at many (N, p) -> (N, r), (N, r).
py::tuple Predict(PyGp& g, const RowArray& x_in, bool include_noise) {
  CheckConditioned(g);
  const int p = g.gp.input_dim(), r = g.gp.output_dim();
  if (x_in.ndim() == 1) {
    g.x = ToVector(x_in, "x", p);
    g.gp.Predict(g.x, &g.mean, &g.var, &g.ws, include_noise);
    return py::make_tuple(g.mean, g.var);
  }
  const Eigen::MatrixXd X = ToMatrix(x_in, "X", -1, p);
  Eigen::MatrixXd M(X.rows(), r), V(X.rows(), r);
  {
    py::gil_scoped_release release;
    for (int i = 0; i < X.rows(); ++i) {
      g.x = X.row(i).transpose();
      g.gp.Predict(g.x, &g.mean, &g.var, &g.ws, include_noise);
      M.row(i) = g.mean.transpose();
      V.row(i) = g.var.transpose();
    }
  }
  return py::make_tuple(M, V);
}

// Median seconds per input of the C++ Predict loop over X (the binding benchmark's peer).
double TimePredictLoop(PyGp& g, const RowArray& x_in, int repeats) {
  CheckConditioned(g);
  const Eigen::MatrixXd X = ToMatrix(x_in, "X", -1, g.gp.input_dim());
  py::gil_scoped_release release;
  std::vector<double> seconds;
  for (int k = 0; k < repeats; ++k) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < X.rows(); ++i) {
      g.x = X.row(i).transpose();
      g.gp.Predict(g.x, &g.mean, &g.var, &g.ws);
    }
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / X.rows());
  }
  std::sort(seconds.begin(), seconds.end());
  return seconds[seconds.size() / 2];
}

py::list HyperparametersOf(const PyGp& g) {
  CheckConditioned(g);
  py::list out;
  const Eigen::VectorXd noise = g.gp.noise_variances();
  for (const learning::Hyperparameters& h : g.gp.hyperparameters()) {
    py::dict d;
    d["signal_variance"] = h.signal_variance();
    d["length_scales"] = Eigen::VectorXd(h.length_scales());
    d["noise_variance"] = h.noise_variance();
    out.append(d);
  }
  return out;
}

}  // namespace

void BindLearning(py::module_& m) {
  py::class_<PyGp>(m, "GP", "Independent GPs per output on shared inputs (learning/multi_output_gp.h).")
      .def(py::init([](const std::string& kernel, const std::string& mean, int num_inducing, int restarts,
                       uint64_t seed, int threads) {
             return std::make_unique<PyGp>(MultiOutputGp(OptionsOf(kernel, mean, num_inducing, restarts, seed, threads)));
           }),
           py::arg("kernel") = "se", py::arg("mean") = "constant", py::arg("num_inducing") = 0,
           py::arg("restarts") = 3, py::arg("seed") = 1, py::arg("threads") = 1)
      .def_static("load", [](const std::filesystem::path& path) { return std::make_unique<PyGp>(learning::LoadGp(path.string())); },
                  py::arg("path"))
      .def("save", [](const PyGp& g, const std::filesystem::path& path, const std::string& input_kind,
                      const std::vector<double>& input_scale) {
             CheckConditioned(g);
             learning::GpInputRecord record{input_kind, input_scale};
             if (record.recorded() && static_cast<int>(input_scale.size()) != g.gp.input_dim()) {
               throw py::value_error("input_scale: expected " + std::to_string(g.gp.input_dim()) +
                                     " values (one per input) with input_kind");
             }
             learning::SaveGp(g.gp, path.string(), record);
           }, py::arg("path"), py::arg("input_kind") = "", py::arg("input_scale") = std::vector<double>{},
           "Writes gp.yaml; input_kind (q, qu or u) and input_scale (per input) record what x means, "
           "as softdob_learn_psi does, so that the Estimator refuses another input.")
      .def("fit", [](PyGp& g, const RowArray& X_in, const RowArray& Y_in) {
             const Eigen::MatrixXd X = ToMatrix(X_in, "X", -1, X_in.ndim() == 1 ? 1 : -1);
             const Eigen::MatrixXd Y = ToMatrix(Y_in, "Y", X.rows(), Y_in.ndim() == 1 ? 1 : -1);
             learning::MultiOutputFitSummary s;
             {
               py::gil_scoped_release release;
               s = g.gp.Fit(X, Y);
             }
             return SummaryOf(s);
           }, py::arg("X"), py::arg("Y"), "Hyperparameters by marginal likelihood, then conditioned (GIL released).")
      .def("predict", &Predict, py::arg("x"), py::arg("include_noise") = false,
           "(mean, variance) at x (p,) or at each row of X (N, p).")
      .def("append", [](PyGp& g, const RowArray& x, const RowArray& y) {
             CheckConditioned(g);
             g.gp.Append(ToVector(x, "x", g.gp.input_dim()), ToVector(y, "y", g.gp.output_dim()));
           }, py::arg("x"), py::arg("y"))
      .def("refit", [](PyGp& g) {
             CheckConditioned(g);
             learning::MultiOutputFitSummary s;
             {
               py::gil_scoped_release release;
               s = g.gp.Refit();
             }
             return SummaryOf(s);
           })
      .def_property_readonly("input_dim", [](const PyGp& g) { return g.gp.input_dim(); })
      .def_property_readonly("output_dim", [](const PyGp& g) { return g.gp.output_dim(); })
      .def_property_readonly("num_samples", [](const PyGp& g) { return g.gp.conditioned() ? g.gp.num_samples() : 0; })
      .def_property_readonly("hyperparameters", &HyperparametersOf)
      .def("_time_predict_loop", &TimePredictLoop, py::arg("X"), py::arg("repeats") = 5);
}

}  // namespace softdob::python
