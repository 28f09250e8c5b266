#include "estimation/learned_observer.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "problems/errors.h"

namespace softdob {

const char* GpInputName(GpInput input) {
  return input == GpInput::kQ ? "q" : input == GpInput::kU ? "u" : "qu";
}

GpInput ParseGpInput(const std::string& name) {
  if (name == "q") return GpInput::kQ;
  if (name == "qu") return GpInput::kQU;
  if (name == "u") return GpInput::kU;
  throw InputError("", 0, "gp input", "expected q, qu or u, got '" + name + "'");
}

void GpInputOptions::MakeInput(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                               Eigen::VectorXd* x) const {
  if (input == GpInput::kQ) {
    *x = q;
    return;
  }
  if (input == GpInput::kU) {
    *x = u_scale * u;
    return;
  }
  x->resize(q.size() + u.size());
  x->head(q.size()) = q;
  x->tail(u.size()) = u_scale * u;
}

double GpInputOptions::Gate(double var, double prior) const {
  if (!gate) return 1.0;
  const double certainty = prior > 0.0 ? 1.0 - var / prior : 0.0;
  return std::clamp((certainty - gate_lower) / (gate_upper - gate_lower), 0.0, 1.0);
}

bool GpInputOptions::IsValid(std::string* error) const {
  if (!(u_scale > 0) || !std::isfinite(u_scale)) {
    *error = "inputs.u_scale must be positive and finite";
    return false;
  }
  if (gate && !(gate_lower >= 0.0 && gate_lower < gate_upper && gate_upper <= 1.0)) {
    *error = "inputs.gate_lower, gate_upper: need 0 <= lower < upper <= 1, got " +
             std::to_string(gate_lower) + ", " + std::to_string(gate_upper);
    return false;
  }
  return true;
}

learning::GpInputRecord MakeGpInputRecord(const GpInputOptions& inputs, int nq, int nu) {
  learning::GpInputRecord r;
  r.kind = GpInputName(inputs.input);
  if (inputs.input != GpInput::kU) r.scale.assign(nq, 1.0);
  if (inputs.input != GpInput::kQ) r.scale.insert(r.scale.end(), nu, inputs.u_scale);
  return r;
}

void ApplyGpInputRecord(const learning::GpInputRecord& record, const std::string& file, int nq,
                        int nu, bool kind_given, bool scale_given, GpInputOptions* inputs) {
  if (!record.recorded()) return;
  GpInput kind;
  try {
    kind = ParseGpInput(record.kind);
  } catch (const InputError&) {
    throw InputError(file, 0, "input.kind", "unknown GP input '" + record.kind + "' (q, qu or u)");
  }
  if (kind_given && kind != inputs->input) {
    throw InputError(file, 0, "input.kind",
                     "the GP was trained with input " + record.kind + ", but --gp_input=" +
                         GpInputName(inputs->input) + " was given (omit --gp_input to use the file's)");
  }
  GpInputOptions from_file = *inputs;
  from_file.input = kind;
  if (static_cast<int>(record.scale.size()) != from_file.InputDim(nq, nu)) {
    throw InputError(file, 0, "input_dim",
                     "model saved for input dimension " + std::to_string(record.scale.size()) +
                         ", expected " + std::to_string(from_file.InputDim(nq, nu)) + " for input " +
                         record.kind + " (nq = " + std::to_string(nq) + ", nu = " + std::to_string(nu) + ")");
  }
  if (kind != GpInput::kQ) from_file.u_scale = record.scale.back();
  const learning::GpInputRecord expected = MakeGpInputRecord(from_file, nq, nu);
  if (expected.scale != record.scale) {
    throw InputError(file, 0, "input.scale",
                     "not the scales of input " + record.kind + " for nq = " + std::to_string(nq) +
                         ", nu = " + std::to_string(nu) + " (1 per q, one u_scale per u)");
  }
  if (scale_given && kind != GpInput::kQ &&
      std::abs(from_file.u_scale - inputs->u_scale) > 1e-9 * from_file.u_scale) {
    std::ostringstream msg;
    msg << std::setprecision(6) << "the GP was trained with u scaled by " << from_file.u_scale
        << ", but --gp_u_scale=" << inputs->u_scale
        << " was given (omit --gp_u_scale to use the file's)";
    throw InputError(file, 0, "input.scale", msg.str());
  }
  inputs->input = kind;
  inputs->u_scale = from_file.u_scale;
}

GpCorrection::GpCorrection(std::shared_ptr<learning::MultiOutputGp> gp, int nq, int nu,
                           const GpInputOptions& inputs)
    : gp_(std::move(gp)), nq_(nq), nu_(nu), inputs_(inputs) {
  CHECK(gp_ != nullptr);
  std::string error;
  CHECK(inputs_.IsValid(&error)) << error;
  CheckGp();
}

void GpCorrection::CheckGp() const {
  if (!gp_->conditioned()) return;
  CHECK_EQ(gp_->input_dim(), inputs_.InputDim(nq_, nu_))
      << "GP input dimension: expected " << inputs_.InputDim(nq_, nu_) << ", got "
      << gp_->input_dim();
  CHECK_EQ(gp_->output_dim(), nq_) << "GP output dimension: expected " << nq_ << ", got "
                                   << gp_->output_dim();
}

void GpCorrection::Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                        Eigen::VectorXd* psi) {
  if (!gp_->conditioned()) {
    psi->setZero(nq_);
    return;
  }
  inputs_.MakeInput(q, u, &x_);
  if (!inputs_.gate) {
    gp_->Predict(x_, psi, nullptr, &ws_);
    return;
  }
  gp_->Predict(x_, psi, &var_, &ws_);
  ApplyGate(psi, nullptr);
}

void GpCorrection::ApplyGate(Eigen::VectorXd* mean, const Eigen::VectorXd* variance) {
  if (!inputs_.gate) return;
  const Eigen::VectorXd& var = variance != nullptr ? *variance : var_;
  for (int j = 0; j < nq_; ++j) (*mean)[j] *= inputs_.Gate(var[j], gp_->prior_variance(j));
}

void GpCorrection::CalcWithVariance(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                    Eigen::VectorXd* mean, Eigen::VectorXd* variance) {
  if (!gp_->conditioned()) {
    mean->setZero(nq_);
    variance->setZero(nq_);
    return;
  }
  CheckGp();
  inputs_.MakeInput(q, u, &x_);
  gp_->Predict(x_, mean, variance, &ws_);
  ApplyGate(mean, variance);
}

void GpCorrection::CalcCoverage(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                Eigen::VectorXd* distance) {
  distance->setConstant(nq_, std::numeric_limits<double>::infinity());
  if (!gp_->conditioned()) return;
  CheckGp();
  inputs_.MakeInput(q, u, &x_);
  for (int j = 0; j < nq_; ++j) (*distance)[j] = gp_->NearestInputDistance(j, x_);
}

std::unique_ptr<DisturbanceObserver> MakeLearnedConstantGainObserver(
    const Model& model, double gamma0, std::shared_ptr<ModelCorrection> correction,
    const ObserverOptions& options) {
  auto observer = MakeConstantGainObserver(model, gamma0, options);
  observer->SetModelCorrection(std::move(correction));
  return observer;
}

std::unique_ptr<DisturbanceObserver> MakeLearnedVariableGainObserver(
    const Model& model, const VariableGainParams& params,
    std::shared_ptr<ModelCorrection> correction, const ObserverOptions& options) {
  auto observer = MakeVariableGainObserver(model, params, options);
  observer->SetModelCorrection(std::move(correction));
  return observer;
}

}  // namespace softdob
