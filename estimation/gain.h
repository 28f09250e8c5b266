#ifndef SOFTDOB_ESTIMATION_GAIN_H_
#define SOFTDOB_ESTIMATION_GAIN_H_

// Gain schedules gamma(eta, u) [1/s] of the general observer class, the paper's eq. (3),
// and their derivatives by automatic differentiation (ceres::Jet).
//
// The observer needs gamma and its time derivative
//     gamma' = grad_eta(gamma) . eta' + grad_u(gamma) . u'
// for the correction factor (1 + gamma'/gamma^2) of eq. (3). q' is never measured, so a
// gain must not depend on q directly (the functor signature has no q): eq. (3)'s
// grad_q(gamma) q' term is then zero by construction. A gain that depends on q should do
// so through the filter state eta (eq. (12) does: eta3 is a filtered qdd).
//
// A gain is written once as a templated functor,
//     struct MyGain {
//       template <typename T> T operator()(const T* eta, const T* u) const;
//     };
// and wrapped in AutoDiffGain<MyGain>, which evaluates gamma' as ONE forward-mode pass
// with ceres::Jet<double, 1> seeded along (eta', u') (a directional derivative: the cost
// is that of one evaluation, independent of the sizes of eta and u), and the full gradient
// in chunks of Jet<double, 4> (for tests and diagnostics). The functor must be smooth and
// Jet-safe (no sqrt or division at zero). The Jet code is instantiated where
// AutoDiffGain<Functor> is instantiated: gain.cc for the two gains below.

#include <ceres/jet.h>
#include <glog/logging.h>

#include <algorithm>
#include <string>
#include <vector>

namespace softdob {

// Type-erased gain used by DisturbanceObserver. Methods are non-const because they use
// preallocated scratch (no allocation per call).
class GainFunction {
 public:
  virtual ~GainFunction() = default;
  virtual int eta_size() const = 0;
  virtual int u_size() const = 0;
  // Returns gamma(eta, u) and writes gamma' = grad_eta . eta_dot + grad_u . u_dot.
  // Arrays have eta_size() and u_size() entries; u_dot may be null (treated as 0).
  virtual double Evaluate(const double* eta, const double* u, const double* eta_dot,
                          const double* u_dot, double* gamma_dot) = 0;
  // Returns gamma and writes the full gradient (eta_size() and u_size() entries).
  virtual double Gradient(const double* eta, const double* u, double* grad_eta,
                          double* grad_u) = 0;
  virtual std::string Describe() const = 0;
};

template <typename Functor>
class AutoDiffGain final : public GainFunction {
 public:
  static constexpr int kStride = 4;
  using Jet1 = ceres::Jet<double, 1>;
  using JetS = ceres::Jet<double, kStride>;

  AutoDiffGain(const Functor& functor, int eta_size, int u_size, std::string description)
      : functor_(functor),
        eta_size_(eta_size),
        u_size_(u_size),
        description_(std::move(description)),
        eta1_(eta_size),
        u1_(u_size),
        etas_(eta_size),
        us_(u_size) {
    CHECK_GE(eta_size, 0);
    CHECK_GE(u_size, 0);
  }

  int eta_size() const override { return eta_size_; }
  int u_size() const override { return u_size_; }
  const Functor& functor() const { return functor_; }
  std::string Describe() const override { return description_; }

  double Evaluate(const double* eta, const double* u, const double* eta_dot,
                  const double* u_dot, double* gamma_dot) override {
    // Seed the dual part along (eta', u'): the result's dual part is grad(gamma) . x'.
    for (int i = 0; i < eta_size_; ++i) {
      eta1_[i].a = eta[i];
      eta1_[i].v[0] = eta_dot[i];
    }
    for (int i = 0; i < u_size_; ++i) {
      u1_[i].a = u[i];
      u1_[i].v[0] = u_dot != nullptr ? u_dot[i] : 0.0;
    }
    const Jet1 g = functor_(eta1_.data(), u1_.data());
    *gamma_dot = g.v[0];
    return g.a;
  }

  double Gradient(const double* eta, const double* u, double* grad_eta,
                  double* grad_u) override {
    const int total = eta_size_ + u_size_;
    for (int i = 0; i < eta_size_; ++i) etas_[i] = JetS(eta[i]);
    for (int i = 0; i < u_size_; ++i) us_[i] = JetS(u[i]);
    double value = 0.0;
    if (total == 0) return functor_(etas_.data(), us_.data()).a;
    for (int start = 0; start < total; start += kStride) {
      const int end = std::min(total, start + kStride);
      for (int j = start; j < end; ++j) Seed(j, j - start, 1.0);
      const JetS g = functor_(etas_.data(), us_.data());
      value = g.a;
      for (int j = start; j < end; ++j) {
        const double d = g.v[j - start];
        if (j < eta_size_) {
          grad_eta[j] = d;
        } else {
          grad_u[j - eta_size_] = d;
        }
        Seed(j, j - start, 0.0);
      }
    }
    return value;
  }

 private:
  void Seed(int var, int lane, double value) {
    if (var < eta_size_) {
      etas_[var].v[lane] = value;
    } else {
      us_[var - eta_size_].v[lane] = value;
    }
  }

  Functor functor_;
  int eta_size_;
  int u_size_;
  std::string description_;
  std::vector<Jet1> eta1_, u1_;
  std::vector<JetS> etas_, us_;
};

// Eq. (11): gamma = gamma0 (constant).
struct ConstantGain {
  double gamma0 = 10.0;  // [1/s]
  template <typename T>
  T operator()(const T* /*eta*/, const T* /*u*/) const {
    return T(gamma0);
  }
};

// Eq. (12): gamma = gamma0 / (2 (1 + ||w eta3||^2)), eta3 = eta[eta3_offset, +nq), the
// filtered qdd of ThirdOrderFilter [m/s^2]; w [s^2/m] is the desensitisation weight (the
// paper's 10). gamma is in (0, gamma0 / 2].
struct DesensitizedGain {
  double gamma0 = 10.0;  // [1/s]
  double weight = 10.0;  // [s^2/m]
  int nq = 0;
  int eta3_offset = 0;
  template <typename T>
  T operator()(const T* eta, const T* /*u*/) const {
    T s2(0.0);
    for (int i = 0; i < nq; ++i) s2 += eta[eta3_offset + i] * eta[eta3_offset + i];
    return T(0.5 * gamma0) / (T(1.0) + T(weight * weight) * s2);
  }
};

extern template class AutoDiffGain<ConstantGain>;
extern template class AutoDiffGain<DesensitizedGain>;

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_GAIN_H_
