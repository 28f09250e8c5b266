#include "estimation/learned_observer.h"

#include <glog/logging.h>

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

GpCorrection::GpCorrection(std::shared_ptr<learning::MultiOutputGp> gp, int nq, int nu,
                           const GpInputOptions& inputs)
    : gp_(std::move(gp)), nq_(nq), nu_(nu), inputs_(inputs) {
  CHECK(gp_ != nullptr);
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
  gp_->Predict(x_, psi, nullptr, &ws_);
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
