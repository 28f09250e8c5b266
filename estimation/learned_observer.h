#ifndef SOFTDOB_ESTIMATION_LEARNED_OBSERVER_H_
#define SOFTDOB_ESTIMATION_LEARNED_OBSERVER_H_

// The learned observer of the paper's eqs. (13)/(14):
//     D qhat' = -K q - G(q) + A(q) u + Psi_hat(q) + c tau_hat,
//     tau_hat = gamma D (q - qhat).
// SIGN: eq. (14) prints tau_hat = gamma D (qhat - q); with that sign the estimate
// diverges (tau_hat' = -gamma (tau_ext - tau_hat) has its pole at +gamma). The correct
// sign, (q - qhat), is the one of eq. (11) and is used here (docs/paper.md, departure 3).
// On the model with an unmodelled term Psi, eq. (13) D qd = -K q - G + A u + Psi(q) +
// tau_ext, Theorem 1 then gives tau_hat' = gamma (tau_ext + Psi - Psi_hat - tau_hat):
// with Psi_hat = Psi the bias vanishes; the mean error is bounded by the GP's error
// (Theorem 3).
//
// Psi_hat is any fitted multi-output GP of learning/ (output dimension nq) evaluated at
// GpInput::kQ (x = q, p = nq) or GpInput::kQU (x = [q; u_scale * u], p = nq + nu). The
// constant-gain (eq. 11) and variable-gain (eq. 12) forms are the nominal observers of
// disturbance_observer.h with a ModelCorrection (GpCorrection) attached, so their
// discretisation and stability statements carry over unchanged.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include "estimation/disturbance_observer.h"
#include "learning/gp_io.h"
#include "learning/multi_output_gp.h"
#include "learning/predict_workspace.h"

namespace softdob {

enum class GpInput {
  kQ,   // x = q (nq)
  kQU,  // x = [q; u_scale u] (nq + nu)
  kU,   // x = u_scale u (nu): Psi_hat of the steady state reached under u (see below)
};
// kU: with few steady states and mocap noise, an ARD fit on q can pick length scales far
// below the noise (on the twin: e^-10 m = 45 um against 0.2 mm noise), and Psi_hat(noisy q)
// then falls back to the GP mean. u is noise-free; at contact-free steady states q is a
// function of u, so Psi(q_ss(u)) is a function of u (contacts then move q, not u: Psi_hat
// is the contact-free correction at the same input).
const char* GpInputName(GpInput input);
// "q", "qu" or "u"; throws InputError otherwise.
GpInput ParseGpInput(const std::string& name);

// Confidence gating (issue 19). Away from its training data a GP's mean reverts to its
// mean function (a constant fitted to 9 holds, say), which is no better than the nominal
// model and often worse. So the correction applied is, per output j,
//     Psi_hat_j = g_j mu_j,   g_j = clamp((c_j - gate_lower) / (gate_upper - gate_lower), 0, 1),
//     c_j = 1 - var_j / sigma_f,j^2   (the certainty: posterior against prior variance),
// so Psi_hat = 0 EXACTLY (the nominal observer) where c_j <= gate_lower, and the full mean
// where c_j >= gate_upper. The defaults come from the squared-exponential kernel's geometry,
// not from any evaluation set: one training input at distance d gives c ~ exp(-d^2 / l^2), so
// 0.5 is d ~ 0.8 length scales and 0.05 is d ~ 1.7 length scales. The variance that goes
// into the predicted covariance is the GP's posterior variance var (-> sigma_f^2 far from
// the data). The error left, Psi - g mu, also has a mean (1 - g) mu; it is not added: where
// the gate is off the observer is the nominal one, whose model error at postures it was not
// trained on is what the calibrated model-error term of estimate_covariance.h measures (on
// calibration holds, which are not training states either), so adding it would count that
// error twice. (A first version added ((1 - g) mu)^2; on the quick held-out run, seed 303, it
// made the paper arm's learned observer 30x too conservative, 0.04 % false alarms for 1 %:
// found on an evaluation set, so say so, see docs/evaluation.md.)
// The distances hold for the SE kernel near one training input with sigma_n^2 << sigma_f^2;
// at a training input itself c = sigma_f^2 / (sigma_f^2 + sigma_n^2) (Matern 5/2: similar near
// the data), so a GP whose noise is as large as its signal is damped even in-sample. With the
// gate on, Calc also computes the predictive variance (O(N^2) per sample for an exact GP
// instead of O(N); O(M^2) sparse).
// gate = false: the paper's Psi_hat = mu everywhere.
struct GpInputOptions {
  GpInput input = GpInput::kQ;
  // Scale of u inside the GP input for kQU / kU (the twin's pressures in Pa: 1e-5 gives
  // bar). softdob_learn_psi's default chooses it from the data (1 / the largest range of a
  // u coordinate) and records it in gp.yaml.
  double u_scale = 1e-5;
  bool gate = true;
  double gate_lower = 0.05;
  double gate_upper = 0.5;
  int InputDim(int nq, int nu) const {
    return input == GpInput::kQ ? nq : input == GpInput::kU ? nu : nq + nu;
  }
  // Writes the GP input x (resized) for (q, u).
  void MakeInput(const Eigen::VectorXd& q, const Eigen::VectorXd& u, Eigen::VectorXd* x) const;
  // The gate g in [0, 1] for a predictive variance var of an output of prior variance prior.
  double Gate(double var, double prior) const;
  bool IsValid(std::string* error) const;
};

// gp.yaml's record of the input (learning/gp_io.h): kind GpInputName(input), scale 1 for
// each q and u_scale for each u coordinate of x.
learning::GpInputRecord MakeGpInputRecord(const GpInputOptions& inputs, int nq, int nu);
// Applies a file's record to inputs: its kind and u_scale replace inputs' unless the caller
// set them itself (kind_given / scale_given), in which case a mismatch throws InputError
// naming the file and the field (input.kind, input.scale), so that a GP trained on one input
// is never fed another. A file without a record leaves inputs as they are. Also refuses a
// record whose kind is unknown or whose scales are not of this kind's form.
void ApplyGpInputRecord(const learning::GpInputRecord& record, const std::string& file, int nq,
                        int nu, bool kind_given, bool scale_given, GpInputOptions* inputs);

// Psi_hat(q, u) = the GP's predictive mean, gated by its certainty (above). The GP is shared (Algorithm 1 appends to it
// between samples); while it is not conditioned (no data yet) Psi_hat = 0. Throws
// learning::DataError from Predict for a non-finite input. CHECKs: when conditioned, the
// GP's input dimension is inputs.InputDim(nq, nu) and its output dimension nq.
class GpCorrection final : public ModelCorrection {
 public:
  GpCorrection(std::shared_ptr<learning::MultiOutputGp> gp, int nq, int nu,
               const GpInputOptions& inputs = {});
  int nq() const override { return nq_; }
  int nu() const override { return nu_; }
  void Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& u, Eigen::VectorXd* psi) override;
  // Psi_hat (the gated mean, as Calc) and the GP's posterior variance var of Psi (above),
  // nq each; 0 when unconditioned.
  void CalcWithVariance(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                        Eigen::VectorXd* mean, Eigen::VectorXd* variance);
  // Issue 19's coverage of (q, u): per output j, the distance of the GP input
  // inputs.MakeInput(q, u) to the nearest training (sparse: inducing) input in output j's
  // own length scales (MultiOutputGp::NearestInputDistance), nq values; +infinity while the
  // GP has no data. r <~ 1 is where the GP has seen enough to correct; past ~1.7 the gate is
  // closed (above).
  void CalcCoverage(const Eigen::VectorXd& q, const Eigen::VectorXd& u, Eigen::VectorXd* distance);
  const learning::MultiOutputGp& gp() const { return *gp_; }
  const std::shared_ptr<learning::MultiOutputGp>& shared_gp() const { return gp_; }
  const GpInputOptions& inputs() const { return inputs_; }

 private:
  void CheckGp() const;
  std::shared_ptr<learning::MultiOutputGp> gp_;
  int nq_, nu_;
  GpInputOptions inputs_;
  // Multiplies mean by the gate of each output's variance (var_ when variance is null).
  void ApplyGate(Eigen::VectorXd* mean, const Eigen::VectorXd* variance);
  learning::PredictWorkspace ws_;
  Eigen::VectorXd x_, var_;
};

// Psi_hat given by a function (tests: Psi_hat = Psi exact). fn(q, u, psi) writes nq values.
class FunctionCorrection final : public ModelCorrection {
 public:
  using Fn = std::function<void(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                Eigen::VectorXd* psi)>;
  FunctionCorrection(int nq, int nu, Fn fn) : nq_(nq), nu_(nu), fn_(std::move(fn)) {}
  int nq() const override { return nq_; }
  int nu() const override { return nu_; }
  void Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& u, Eigen::VectorXd* psi) override {
    psi->resize(nq_);
    fn_(q, u, psi);
  }

 private:
  int nq_, nu_;
  Fn fn_;
};

// Eq. (14) with constant gain gamma0 (> 0, [1/s]; the paper's arm: 0.5) and correction
// Psi_hat. correction may be null (then the nominal eq. (11)). CHECKs sizes.
std::unique_ptr<DisturbanceObserver> MakeLearnedConstantGainObserver(
    const Model& model, double gamma0, std::shared_ptr<ModelCorrection> correction,
    const ObserverOptions& options = {});
// Eq. (14) with the variable gain of eq. (12).
std::unique_ptr<DisturbanceObserver> MakeLearnedVariableGainObserver(
    const Model& model, const VariableGainParams& params,
    std::shared_ptr<ModelCorrection> correction, const ObserverOptions& options = {});

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_LEARNED_OBSERVER_H_
