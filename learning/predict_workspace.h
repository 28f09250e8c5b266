#ifndef SOFTDOB_LEARNING_PREDICT_WORKSPACE_H_
#define SOFTDOB_LEARNING_PREDICT_WORKSPACE_H_

#include <Eigen/Core>

namespace softdob::learning {

// Scratch buffers for prediction, owned by the caller (one per thread), so that Predict is
// const, allocation-free after the first call at a given model size, and thread-safe.
struct PredictWorkspace {
  Eigen::VectorXd k;  // kernel vector k(X or Z, x)
  Eigen::VectorXd h;  // mean basis h(x)
  Eigen::VectorXd a;  // whitened kernel vector (sparse)
};

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_PREDICT_WORKSPACE_H_
