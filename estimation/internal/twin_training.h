#ifndef SOFTDOB_ESTIMATION_INTERNAL_TWIN_TRAINING_H_
#define SOFTDOB_ESTIMATION_INTERNAL_TWIN_TRAINING_H_

// The learned observer as set up for the digital twin of the paper's arm (shared by the
// twin and detection claims of softdob_reproduce): gamma = 0.5 1/s (the paper's arm), the
// GP of Psi_hat on u [bar] (learned_observer.h, GpInput::kU: with q as input and 9 samples
// the fitted q length scales fall below the mocap noise), Algorithm 1 with the twin's
// steady-state test (||qhat'|| low-passed 0.5 s < 3e-3 m/s with u held for 8 s = 4 / gamma;
// the mocap noise makes the raw ||qhat'|| ~ 3e-3 m/s, algorithm1.h).

#include <memory>

#include "estimation/algorithm1.h"
#include "estimation/learned_observer.h"
#include "learning/multi_output_gp.h"
#include "problems/twin.h"

namespace softdob {

constexpr double kTwinGamma = 0.5;  // [1/s]

GpInputOptions TwinGpInputs();
Algorithm1Options TwinAlgorithm1Options();

struct TwinPsi {
  std::shared_ptr<learning::MultiOutputGp> gp;  // null when training failed
  TrainingResult training;
  learning::MultiOutputFitSummary fit;
};
// Algorithm 1 over a contact-free training log, then one Refit of the hyperparameters.
TwinPsi TrainTwinPsi(const Model& nominal, const TwinLog& training_log);

// The learned observer (eq. 14, constant gain kTwinGamma) with Psi_hat = gp (null: the
// nominal eq. 11), shared so callers can also read the GP's variance.
std::unique_ptr<DisturbanceObserver> MakeTwinObserver(
    const Model& nominal, const std::shared_ptr<learning::MultiOutputGp>& gp,
    std::shared_ptr<GpCorrection>* correction = nullptr);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_INTERNAL_TWIN_TRAINING_H_
