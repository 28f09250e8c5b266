#include "estimation/internal/twin_training.h"

namespace softdob {

GpInputOptions TwinGpInputs() {
  GpInputOptions o;
  o.input = GpInput::kU;
  o.u_scale = 1e-5;
  // The paper's Psi_hat (the GP mean everywhere): the twin and detect claims reproduce the
  // paper's experiments; the gate's effect on the twin has claims of its own
  // (twin.gp_error_*_gated), and the held-out protocol runs softdob's default (gated).
  o.gate = false;
  return o;
}

Algorithm1Options TwinAlgorithm1Options() {
  Algorithm1Options ao;
  ao.qhat_dot_threshold = 3e-3;
  ao.qhat_dot_filter_time = 0.5;
  ao.dwell_time = 8.0;
  ao.u_tolerance = 1.0;
  ao.max_appends_per_hold = 1;
  ao.inputs = TwinGpInputs();
  return ao;
}

TwinPsi TrainTwinPsi(const Model& nominal, const TwinLog& training_log) {
  TwinPsi out;
  Algorithm1Trainer trainer(nominal, kTwinGamma, TwinAlgorithm1Options());
  out.training = RunAlgorithm1(&trainer, training_log.t, training_log.q, training_log.u);
  if (trainer.Refit(&out.fit)) out.gp = trainer.gp();
  return out;
}

std::unique_ptr<DisturbanceObserver> MakeTwinObserver(
    const Model& nominal, const std::shared_ptr<learning::MultiOutputGp>& gp,
    std::shared_ptr<GpCorrection>* correction) {
  std::shared_ptr<GpCorrection> c;
  if (gp) c = std::make_shared<GpCorrection>(gp, nominal.nq(), nominal.nu(), TwinGpInputs());
  if (correction) *correction = c;
  return MakeLearnedConstantGainObserver(nominal, kTwinGamma, c);
}

}  // namespace softdob
