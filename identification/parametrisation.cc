#include "identification/parametrisation.h"

#include <glog/logging.h>

#include <cmath>

namespace softdob {

bool ParseStiffnessParametrisation(const std::string& s, StiffnessParametrisation* out) {
  if (s == "per_coordinate") {
    *out = StiffnessParametrisation::kPerCoordinate;
  } else if (s == "per_segment") {
    *out = StiffnessParametrisation::kPerSegment;
  } else {
    return false;
  }
  return true;
}

bool ParseActuationParametrisation(const std::string& s, ActuationParametrisation* out) {
  if (s == "fixed") {
    *out = ActuationParametrisation::kFixed;
  } else if (s == "global") {
    *out = ActuationParametrisation::kGlobalSlope;
  } else if (s == "per_chamber") {
    *out = ActuationParametrisation::kPerChamber;
  } else {
    return false;
  }
  return true;
}

const char* StiffnessParametrisationName(StiffnessParametrisation p) {
  return p == StiffnessParametrisation::kPerCoordinate ? "per_coordinate" : "per_segment";
}

const char* ActuationParametrisationName(ActuationParametrisation p) {
  switch (p) {
    case ActuationParametrisation::kFixed:
      return "fixed";
    case ActuationParametrisation::kGlobalSlope:
      return "global";
    case ActuationParametrisation::kPerChamber:
      return "per_chamber";
  }
  return "?";
}

namespace {
const char* CoordName(const Model& model, int i, int* segment) {
  for (int s = 0; s < model.num_segments(); ++s) {
    const int o = model.offset(s);
    if (i >= o && i < o + model.dofs(s)) {
      *segment = s;
      static const char* kNames[] = {"dx", "dy", "dL"};
      return kNames[i - o];
    }
  }
  *segment = -1;
  return "?";
}
}  // namespace

ParameterMap MakeParameterMap(const Model& model, StiffnessParametrisation stiffness,
                              ActuationParametrisation actuation, std::string* note) {
  ParameterMap map;
  const int nq = model.nq();
  map.k_index.assign(nq, -1);
  for (int i = 0; i < nq; ++i) {
    int seg = 0;
    const std::string c = CoordName(model, i, &seg);
    map.d_names.push_back("damping.q" + std::to_string(i) + " (segment " +
                          std::to_string(seg + 1) + " " + c + ")");
  }
  if (stiffness == StiffnessParametrisation::kPerCoordinate) {
    for (int i = 0; i < nq; ++i) {
      int seg = 0;
      const std::string c = CoordName(model, i, &seg);
      map.k_index[i] = i;
      map.k_names.push_back("stiffness.q" + std::to_string(i) + " (segment " +
                            std::to_string(seg + 1) + " " + c + ")");
    }
  } else {
    for (int s = 0; s < model.num_segments(); ++s) {
      const int o = model.offset(s);
      map.k_index[o] = map.k_index[o + 1] = map.num_k();
      map.k_names.push_back("stiffness.segment" + std::to_string(s + 1) + ".bending");
      if (model.dofs(s) == 3) {
        map.k_index[o + 2] = map.num_k();
        map.k_names.push_back("stiffness.segment" + std::to_string(s + 1) + ".elongation");
      }
    }
  }
  map.a_index.assign(model.nu(), -1);
  if (actuation != ActuationParametrisation::kFixed &&
      model.input_model != InputModel::kChambers) {
    if (note != nullptr) {
      *note = std::string("actuation '") + ActuationParametrisationName(actuation) +
              "' needs the chambers input model (paired torques have no gain in the model "
              "file): actuation kept fixed";
    }
    actuation = ActuationParametrisation::kFixed;
  }
  if (actuation == ActuationParametrisation::kGlobalSlope) {
    for (int j = 0; j < model.nu(); ++j) map.a_index[j] = 0;
    map.a_names.push_back("actuation.moment_slope");
  } else if (actuation == ActuationParametrisation::kPerChamber) {
    for (int j = 0; j < model.nu(); ++j) {
      map.a_index[j] = j;
      map.a_names.push_back("actuation.gain.u" + std::to_string(j) + " (segment " +
                            std::to_string(j / 4 + 1) + " chamber " +
                            std::to_string(j % 4 + 1) + ")");
    }
  }
  return map;
}

Eigen::VectorXd InitialLogStiffness(const Model& model, const ParameterMap& map) {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(map.num_k());
  Eigen::VectorXd count = Eigen::VectorXd::Zero(map.num_k());
  for (int i = 0; i < model.nq(); ++i) {
    CHECK_GT(model.stiffness(i, i), 0.0) << "K(" << i << "," << i << ") must be positive";
    theta[map.k_index[i]] += std::log(model.stiffness(i, i));
    count[map.k_index[i]] += 1;
  }
  return theta.cwiseQuotient(count);
}

Model ApplyStatics(const Model& initial, const ParameterMap& map, const Eigen::VectorXd& theta_k,
                   const Eigen::VectorXd& theta_a) {
  CHECK_EQ(theta_k.size(), map.num_k());
  CHECK_EQ(theta_a.size(), map.num_a());
  Model m = initial;
  for (int i = 0; i < m.nq(); ++i) m.stiffness(i, i) = std::exp(theta_k[map.k_index[i]]);
  if (map.num_a() == 1) {
    m.chamber_moment_slope = initial.chamber_moment_slope * std::exp(theta_a[0]);
  } else if (map.num_a() > 1) {
    if (m.chamber_gain.empty()) m.chamber_gain.assign(m.nu(), 1.0);
    for (int j = 0; j < m.nu(); ++j) {
      if (map.a_index[j] >= 0) m.chamber_gain[j] *= std::exp(theta_a[map.a_index[j]]);
    }
  }
  return m;
}

Model ApplyDamping(const Model& model, const Eigen::VectorXd& theta_d) {
  CHECK_EQ(theta_d.size(), model.nq());
  Model m = model;
  m.damping = theta_d.array().exp().matrix().asDiagonal();
  return m;
}

}  // namespace softdob
