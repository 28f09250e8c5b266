#ifndef SOFTDOB_PROBLEMS_TWIN_H_
#define SOFTDOB_PROBLEMS_TWIN_H_

// A digital twin of the paper's physical arm (Sec. IV-B): 3 segments of 135 g, 109 mm,
// radius 20 mm, 4 fluidic chambers each (12 pressures), the paper's stiffness, damping and
// pressure slope, hanging under gravity.
//
// The observer uses the NOMINAL model: 3 PCC segments with (dx, dy, dL) each
// (data/models/paper_arm.yaml). The "real" arm is simulated with a richer TRUTH model, so
// the reality gap is produced by physics, not injected:
//  - each physical segment is `subsegments` PCC sub-segments (curvature may vary along it);
//  - their stiffness and damping vary linearly along the segment (base stiffer), with the
//    series compliance equal to the nominal one (sum_j 1/k_j = 1/k);
//  - mild stiffening at large bending (robot_model.h, SegmentTpl::stiffening);
//  - chamber gains that differ by a few percent (seeded).
// With TwinOptions::Nominal() (1 sub-segment, no variation, no stiffening, unit gains) the
// truth model IS the nominal model.
//
// Motion capture is simulated at the sample rate: frames at the physical segment ends,
// with seeded noise (position and orientation), mapped to the nominal coordinates by the
// inverse map (inverse_map.h), as the paper maps OptiTrack frames to q.

#include <cstdint>
#include <string>

#include "problems/signals.h"
#include "problems/simulator.h"

namespace softdob {

struct TwinOptions {
  int subsegments = 4;
  double stiffness_variation = 0.4;   // k_j ~ 1 + v (1/2 - j/(N-1)), base stiffer
  double stiffening = 2.0;            // SegmentTpl::stiffening of every sub-segment
  double gain_spread = 0.04;          // chamber gains 1 + spread * N(0, 1), clipped at 3 sigma
  double mocap_position_noise = 2e-4;      // [m], per axis
  double mocap_rotation_noise = 0.2 * 3.14159265358979323846 / 180.0;  // [rad], per axis
  uint64_t seed = 1;                  // gains
  static TwinOptions Nominal();       // every extra effect off, no mocap noise
};

struct Twin {
  Model nominal;              // 3 segments, nq = 9, nu = 12 (what the observer uses)
  Model truth;                // 3 * subsegments segments, nu = 4 * 3 * subsegments
  Eigen::MatrixXd input_map;  // truth.nu() x nominal.nu(): truth chamber pressures from the 12
  TwinOptions options;
  // Index in truth's frames S_0..S_N of the tip frame of physical segment i (1..3).
  int truth_frame_of(int physical_segment) const;
};

// The paper's arm as a nominal model (the same as data/models/paper_arm.yaml).
Model MakePaperArmModel();
Twin MakeTwin(const TwinOptions& options = TwinOptions());

// A twin run: pressures(t) gives the 12 chamber pressures [Pa]; contacts act on the truth
// body (contact.h); breakpoints as in Scenario.
struct TwinRun {
  std::string name;
  Signal pressures;
  std::vector<PenaltyContact> contacts;
  std::vector<PointLoad> point_loads;  // on the truth body (segment index of truth)
  std::vector<double> breakpoints;
  SimulationOptions options;           // duration, sample rate, integrator
  uint64_t mocap_seed = 1;
};

// What a lab log of the arm would hold, plus ground truth.
struct TwinLog {
  SimulationLog truth;   // the truth model's log (its q has truth coordinates)
  Eigen::VectorXd t;     // samples
  Eigen::MatrixXd q;     // samples x 9: mocap frames mapped to nominal coordinates
  Eigen::MatrixXd q_clean;  // samples x 9: the same map from noise-free frames
  Eigen::MatrixXd frames;   // samples x 21: the noisy mocap frames of segment ends 1..3 in
                            // S_0, per end x, y, z [m], qx, qy, qz, qw (MujocoLog's layout;
                            // WriteLabMotiveExport writes them as a Motive export)
  Eigen::MatrixXd u;     // samples x 12 [Pa]
  Eigen::MatrixXd f_ext; // samples x 3 [N], true total contact force (S_0)
  Eigen::MatrixXd p_ext; // samples x 3 [m], true force-weighted contact point
  bool ok = true;
  std::string error;
};

TwinLog SimulateTwin(const Twin& twin, const TwinRun& run);

// CSV layout of a twin log (readable by softdob_estimate): t, q0..q8, u0..u11, f_ext0..2,
// p_ext0..2, q_clean0..8.
std::vector<std::string> TwinLogColumns();
Eigen::MatrixXd TwinLogTable(const TwinLog& log);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_TWIN_H_
