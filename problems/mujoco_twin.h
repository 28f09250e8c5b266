#ifndef SOFTDOB_PROBLEMS_MUJOCO_TWIN_H_
#define SOFTDOB_PROBLEMS_MUJOCO_TWIN_H_

// An independent-physics twin: a softdob model file turned into a MuJoCo (2.2, C API) model
// of rigid links, simulated by MuJoCo's own integrator and contact solver. The observers'
// PCC model is not in the loop: the twin's truth is a discretised beam, so PCC itself, link
// discretisation, gravity's non-uniform bending, inertia and contact are the reality gap.
//
// The chain (docs/twins.md has the figure and the full derivation). Segment i of rest
// length L_i, radius d_i, mass m_i becomes N links of length l = L_i / N. Joint j of the
// segment sits at arc length (j + 1/2) l from the segment's base (midpoint rule: the chord
// polygon through the joints approximates a constant-curvature arc to O(1/N^2), and the
// segment-end frames sit l/2 beyond the last joint). Each joint is a hinge about the local
// x axis, then a hinge about the local y axis, then (segments with elongation) a slide
// along the local z axis. Every link is two solid cylinders of radius d_i (the halves on
// either side of its midpoint), each of mass m_i / (2 N), so the mass is uniform along the
// body as in the PCC model (problems/dynamics.h).
//
// Stiffness from a beam. The PCC coordinates (dx, dy) of segment i bend it by
// theta = sqrt(dx^2 + dy^2) / d about the axis (dy, -dx, 0) / D in its base frame
// (pcc_segment.h: R(2,0) = dx/D sin(theta)), i.e. by dy/d about x and -dx/d about y. The
// potential 1/2 K_xx dx^2 = 1/2 K_xx d^2 theta^2 of the PCC model equals a beam's
// 1/2 (EI / L) theta^2 when EI = K_xx d^2 L. A chain of N hinges of stiffness
// k = EI / l under the same moment M bends each by M l / EI, in all M L / EI: the PCC arc of
// the beam formula (tested: curvature M / EI within 1 %). Elongation: EA = K_LL L, slides of
// stiffness EA / l in series. Damping is Kelvin-Voigt: c = eta k with the retardation time
// eta = D_aa / K_aa of the nominal coordinate the joint bends (hinge x: dy, hinge y: dx,
// slide: dL). MuJoCo's joint stiffness is spring torque -k (angle - springref), springref 0.
//
// Actuation, from the nominal model's A at q = 0 (robot_model.h) and the work
// u . (generalised force): a generalised force (tau_dx, tau_dy, tau_dL) on segment i is
// the bending moment (M_x, M_y) = (d tau_dy, -d tau_dx) [N m] about the local axes and the
// axial force tau_dL [N]. An internal actuator (a pressurised chamber, a tendon pair) acts
// on every cross-section alike, so the same moment is applied at every hinge of the
// segment (and the same force on every slide): the reactions cancel on the inner links and
// the net load is the couple at the segment's ends. Chambers: tau = slope gain_k / d
// [cos phi_k, sin phi_k, 1] p_k; paired torques (u_x, u_y): (M_x, M_y) = (u_x, u_y).
// Truth chamber gains differ from the nominal ones by `gain_spread` (seeded).
//
// Gravity as in the model file (the world frame is S_0). MuJoCo's implicit integrator
// (implicit in velocity: joint damping and the contact solver's damping), timestep
// `timestep`. Contacts go through MuJoCo's soft-constraint solver: obstacles are boxes,
// capsules and spheres of the world or of mocap bodies; links never collide with each other.
//
// Motion capture: the segment-end frames S_1..S_n (sites), in S_0, at the sample rate,
// with seeded noise (position per axis, and a rotation vector per axis applied in the
// frame), then the inverse map (inverse_map.h) to q, as a lab's pipeline does.
// Ground truth per sample: the contact force on the arm in S_0 (mj_contactForce rotated by
// contact.frame), the force-weighted contact point, and for each contact the body point it
// acts on as (segment, s).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "problems/eigen_types.h"
#include "problems/robot_model.h"
#include "problems/signals.h"

namespace softdob {

// The "truth" options of the twin, read from the model file's `twin:` section
// (ReadMujocoTruthOptions) or set in code. Stiffness, damping and masses come from the
// nominal model unless overridden.
struct MujocoTruthOptions {
  int links_per_segment = 10;
  // Per segment: EI [N m^2], EA [N]; empty: EI = K_xx d^2 L0, EA = K_LL L0 (nominal K).
  std::vector<double> bending_stiffness;
  std::vector<double> axial_stiffness;
  // Link stiffness varies linearly along each segment, k_j = k (1 + g (1/2 - (j + 1/2)/N))
  // (base stiffer for g > 0), with the series compliance kept: sum 1/k_j = N / k.
  double stiffness_gradient = 0.0;
  double gain_spread = 0.0;       // chambers: truth gains 1 + spread N(0, 1), clipped at 3 sigma
  double timestep = 0.005;        // [s] MuJoCo's integration step (Euler, implicit in damping)
  double contact_timeconst = 0.01;  // [s] solref time constant of every contact (>= 2 timestep)
  double contact_damping_ratio = 1.0;
  double mocap_position_noise = 2e-4;                                   // [m] per axis
  double mocap_rotation_noise = 0.2 * 3.14159265358979323846 / 180.0;  // [rad] per axis
  uint64_t seed = 1;              // gains
  // Returns an empty string when consistent, else what is wrong.
  std::string Validate(int num_segments) const;
};

// Reads the `twin:` section of a model file (absent: defaults). Throws InputError naming
// the file and field on a bad value. Keys: links_per_segment, bending_stiffness,
// axial_stiffness, stiffness_gradient, gain_spread, timestep, contact_timeconst,
// contact_damping_ratio, mocap_position_noise, mocap_rotation_noise, seed.
MujocoTruthOptions ReadMujocoTruthOptions(const std::string& model_path, int num_segments);

// A sphere pushed into the body by a force-controlled indenter (a lab's push probe): from
// t_start it sits beside the body point (segment 0-based, fraction s) on the side
// -n, n = `direction` (S_0) made normal to the backbone at the point as it is at each step,
// follows that point and sets its indentation each step so that the measured contact force
// ramps to `force` [N] over `ramp` s, holds until t_end - ramp, and ramps back; then it is
// parked.
struct PointPush {
  int segment = 0;
  double s = 0.5;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  double force = 0.5;
  double t_start = 0.0, t_end = 1.0;
  double ramp = 0.2;
  double radius = 0.005;  // [m]
};

// A pole (a capsule on a mocap body, axis `axis`), scripted in position: from t_start it
// moves along `direction` from p_start to p_start + travel * direction over `approach` s,
// holds until t_end - approach, and returns; while its contact force exceeds force_cap it
// stops advancing (a hand-held or compliantly mounted pole). Positions in S_0.
struct PoleMove {
  Eigen::Vector3d p_start = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  double travel = 0.05;
  double t_start = 0.0, t_end = 1.0;
  double approach = 0.3;
  double radius = 0.01, half_length = 0.1;  // [m] (MJCF: fixed at 0.01 and 0.1)
  double force_cap = 1.0;                    // [N]
};

// A fixed box (the table) of half sizes kTableHalfSize: centre and orientation (world =
// S_0; the box's local axes are the columns of R).
inline const Eigen::Vector3d kTableHalfSize(0.15, 0.15, 0.05);  // [m]
struct BoxObstacle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  double t_appear = 0.0;  // [s] parked before (slid in once the arm has settled)
};

struct MujocoRun {
  std::string name;
  Signal inputs;                    // u(t), nominal nu (Pa or N m)
  double duration = 10.0;           // [s]
  double sample_period = 0.01;      // [s] motion capture (100 Hz)
  std::vector<PointPush> pushes;    // at most one active at a time (CHECKed)
  std::vector<PoleMove> poles;      // one mocap pole, moves scheduled in time order
  std::vector<BoxObstacle> boxes;   // at most one (CHECKed)
  uint64_t mocap_seed = 1;          // the arm starts straight and at rest
};

// One truth contact episode: a maximal run of samples with ||f|| > contact_threshold of
// one obstacle (push k, pole, or box k).
struct MujocoContact {
  std::string kind;      // "push", "pole", "table"
  int source = 0;        // index of the push / pole move / box
  double t_on = 0.0, t_off = 0.0;  // [s] first and last sample above the threshold
  int segment = 0;       // 1-based physical segment of the contact point (mid-contact)
  double s = 0.0;        // fraction along it
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N] mean over the middle half, S_0
};

struct MujocoLog {
  Eigen::VectorXd t;          // samples
  Eigen::MatrixXd q;          // samples x nq: from noisy frames by the inverse map
  Eigen::MatrixXd q_clean;    // samples x nq: exact frames, closed-form map (no least squares)
  Eigen::MatrixXd u;          // samples x nu
  Eigen::MatrixXd f_ext;      // samples x 3 [N] total contact force on the arm (S_0)
  Eigen::MatrixXd p_ext;      // samples x 3 [m] force-weighted contact point (0 when none)
  Eigen::MatrixXd frames;     // samples x 7 n: per segment end e_k (x, y, z, qx, qy, qz, qw), noisy
  std::vector<MujocoContact> contacts;
  double energy_error = 0.0;  // max |E - E0 - W_in + W_diss| / max(E) over the run (no contact)
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;      // CPU time of the simulating thread
  double realtime_factor = 0.0;  // simulated seconds per CPU second (mocap inverse map included)
  bool ok = true;
  std::string error;
};

class MujocoTwin {
 public:
  // `nominal` is the observers' model; the truth is built from it and `options`.
  // Throws InputError when options are inconsistent or MuJoCo rejects the model.
  MujocoTwin(const Model& nominal, const MujocoTruthOptions& options);
  ~MujocoTwin();
  MujocoTwin(const MujocoTwin&) = delete;
  MujocoTwin& operator=(const MujocoTwin&) = delete;

  const Model& nominal() const { return nominal_; }
  const MujocoTruthOptions& options() const { return options_; }
  // The generated MJCF (for inspection and the tool's --write_mjcf).
  const std::string& mjcf() const { return mjcf_; }
  int num_links() const;
  // Number of MuJoCo degrees of freedom (nv).
  int nv() const;

  // Simulates a run (thread-safe: each call has its own mjData).
  MujocoLog Simulate(const MujocoRun& run) const;

  // Static posture under constant inputs and no contact: simulates `settle` s and returns
  // the segment-end frames. For placing obstacles.
  struct Rest {
    std::vector<Eigen::Vector3d> frame_origins;    // S_0..S_n
    std::vector<Eigen::Matrix3d> frame_rotations;  // S_0..S_n
    Eigen::VectorXd q;     // nominal q from the exact frames by the inverse map (least squares)
    Eigen::VectorXd qpos;  // MuJoCo's joint positions (nq of the chain)
  };
  Rest SettleAt(const Eigen::VectorXd& u, double settle) const;
  // World position and backbone tangent of body point (segment 0-based, s) of a rest
  // posture from SettleAt (one settle serves any number of points).
  void BodyPointAtRest(const Rest& rest, int segment, double s, Eigen::Vector3d* p,
                       Eigen::Vector3d* tangent) const;

  struct Impl;

 private:
  Model nominal_;
  MujocoTruthOptions options_;
  std::string mjcf_;
  std::unique_ptr<Impl> impl_;
};

// The MJCF text for a nominal model and truth options (what MujocoTwin loads).
std::string MakeMujocoMjcf(const Model& nominal, const MujocoTruthOptions& options);

// Columns of a twin log CSV (readable by every softdob job): t, q0.., u0.., f_ext0..2,
// p_ext0..2, q_clean0..; and of the frames CSV: t, e{k}_x, e{k}_y, e{k}_z, e{k}_qx, e{k}_qy,
// e{k}_qz, e{k}_qw (k = 1..n, in S_0).
std::vector<std::string> MujocoLogColumns(const Model& nominal);
Eigen::MatrixXd MujocoLogTable(const MujocoLog& log);
std::vector<std::string> MujocoFrameColumns(int num_segments);
Eigen::MatrixXd MujocoFrameTable(const MujocoLog& log);
// contacts.csv: contact, kind (0 push, 1 pole, 2 table), t_on, t_off, segment, s, f0, f1, f2.
std::vector<std::string> MujocoContactColumns();
Eigen::MatrixXd MujocoContactTable(const std::vector<MujocoContact>& contacts);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_MUJOCO_TWIN_H_
