#ifndef SOFTDOB_LEARNING_PREDICT_WORKSPACE_H_
#define SOFTDOB_LEARNING_PREDICT_WORKSPACE_H_

#include <Eigen/Core>

namespace softdob::learning {

// Scratch buffers for prediction, owned by the caller (one per thread), so that Predict is
// const, allocation-free after the first call at a given model size, and thread-safe.
struct PredictWorkspace {
  Eigen::VectorXd k;  // kernel vector k(X or Z, x)
  Eigen::VectorXd h;  // mean basis h(x)
  Eigen::VectorXd a;  // C k (sparse variance)
  Eigen::MatrixXd D2;  // squared differences to the training or inducing inputs (shared)
  Eigen::ArrayXd r2;   // scaled squared distances
};

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_PREDICT_WORKSPACE_H_
