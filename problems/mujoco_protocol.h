#ifndef SOFTDOB_PROBLEMS_MUJOCO_PROTOCOL_H_
#define SOFTDOB_PROBLEMS_MUJOCO_PROTOCOL_H_

// The held-out evaluation protocol on a MuJoCo twin (mujoco_twin.h), the same for every
// arm; docs/evaluation.md gives the reasons. Training, calibration and evaluation draw
// from their own seeds, and no evaluation input is a training hold.
//
// Input patterns. "Direction k" (k = 1..4) of an arm is chamber k of every segment for a
// chamber arm (u_k = input_max), and the paired torque (cos, sin)((k - 1) 90 deg) input_max
// in every segment for a torque arm; "pair k" is directions k and k % 4 + 1 together.
// Random inputs: every input independently uniform, chambers in [0, input_max], torques in
// [-input_max, input_max] (each segment its own draw: evaluation postures are not the
// training patterns, which are the same in every segment).
//
// Runs (all contact-free unless named):
//  - training: the paper's 9 holds (rest, directions 1..4, pairs 1..4) of hold_time, ramps
//    of rise_time; optionally followed by training_random_holds random holds (the richer
//    set), seed training_seed.
//  - calibration: calibration_holds random holds of calibration_hold_time, then
//    calibration_motion_duration s of random steps and ramps as in `motion` (seed
//    calibration_seed), for softdob_estimate --calibration_log: the holds calibrate the
//    noise and model-error terms of the covariance, the motion its motion term.
//  - holds: eval_holds random holds of eval_hold_time (seed eval_seed, stream 1).
//  - motion: motion_duration s of random steps and ramps over the full input range, each
//    segment 1-4 s long, a step (rise_time / 5) or a ramp of 0.5-2 s (stream 2).
//  - fast_motion: as motion, every step, ramp and dwell twice as fast (stream 8; for
//    evaluation only: no calibration or tuning motion is this fast).
//  - pushes (contact): eval_pushes point pushes at push_postures random held postures
//    (stream 3): each push at a segment drawn uniformly, s ~ U[0.1, 0.95], a direction
//    uniform on the circle normal to the backbone there, force ~ U[push_force_min,
//    push_force_max], duration ~ U[1, 4] s, then a gap of ~U[1, 1.5] settle_time.
//  - pole (contact): pole_pushes pushes of a horizontal pole at one random held posture
//    (stream 4), each at a random segment and s, toward a random direction normal to the
//    backbone, indenting by pole_indentation past first touch (stopping early at
//    push_force_max), holding 1-4 s.
//  - table_no_contact / table_contact (contact): direction k at a clear fraction c and a
//    contact fraction c' of input_max against a table edge placed midway between the two
//    tip postures (the paper's Fig. 5, which pushes direction 2 at 50 % and 75 %); k is
//    uniform in 1..4, c ~ U[0.4, 0.6], c' = c + U[0.2, 0.3] (stream 5, DrawTablePlan).
// Every run starts straight at rest and holds zero input for settle_time first. Every
// run's motion-capture noise is drawn from its own seed (training_seed, calibration_seed,
// or eval_seed with a stream per run), so a new evaluation seed redraws everything of the
// evaluation runs: inputs, pushes, the table's plan and the noise.

#include <cstdint>
#include <string>
#include <vector>

#include "problems/mujoco_twin.h"

namespace softdob {

struct MujocoProtocolOptions {
  double input_max = 1e5;          // [Pa] or [N m]
  double push_force_min = 0.3;     // [N]
  double push_force_max = 1.0;     // [N]
  double pole_indentation = 0.004; // [m]
  double settle_time = 8.0;        // [s] before the first input, and the gap scale
  double hold_time = 12.0;         // [s] training holds
  double rise_time = 0.5;          // [s] input ramps of holds
  int training_random_holds = 0;
  uint64_t training_seed = 101;
  int calibration_holds = 8;
  double calibration_hold_time = 24.0;  // softdob_estimate needs 4 / gamma after 5 / gamma
  double calibration_motion_duration = 80.0;  // [s] >= 0, after the holds
  uint64_t calibration_seed = 202;
  uint64_t eval_seed = 1666;  // EvaluationSeeds()[0]; 303, 404, 505 are tuning sets
  int eval_holds = 8;
  double eval_hold_time = 12.0;
  double motion_duration = 120.0;
  int eval_pushes = 36;
  int push_postures = 6;
  int pole_pushes = 6;
  double sample_period = 0.01;     // [s]
  // Returns an empty string when consistent (seeds distinct, counts positive, ...).
  std::string Validate() const;
  // The quick variant (CI): fewer pushes and shorter logs, same seeds.
  MujocoProtocolOptions Quick() const;
};

// Reads the model file's `evaluation:` section (absent: defaults): input_max,
// push_force (a [min, max] pair), pole_indentation, settle_time. Throws InputError with
// file, line and field on a bad value.
MujocoProtocolOptions ReadMujocoProtocolOptions(const std::string& model_path);

// The held-out evaluation seeds (docs/evaluation.md): drawn at random (/dev/urandom) after
// the protocol's and the claims' code was final; softdob_reproduce's full run scores every
// one of them, --quick the first. Never design a rule on them: a seed looked at while
// designing becomes a tuning seed (TuningSeeds) and a new one is drawn.
std::vector<uint64_t> EvaluationSeeds();
// Former evaluation seeds that rules were designed or diagnosed on (303, 404, 505).
std::vector<uint64_t> TuningSeeds();

// The inputs of every posture the named evaluation run holds (the holds run's holds, the
// pushes run's push postures, the pole run's posture, a table run's input), in order; the
// training run's holds for "training". For checking that evaluation postures are not
// training ones (a posture is a function of its input at rest).
std::vector<Eigen::VectorXd> HeldInputs(const MujocoTwin& twin, const MujocoProtocolOptions& o,
                                        const std::string& name);

// The table runs' plan for o.eval_seed (module comment).
struct TablePlan {
  int direction = 2;              // 1..4
  double clear_fraction = 0.5;    // of input_max: the tip stops short of the table
  double contact_fraction = 0.75; // of input_max: the tip would pass the face by as much
};
TablePlan DrawTablePlan(const MujocoProtocolOptions& o);

// The protocol's run names, in the order they are written.
std::vector<std::string> MujocoExperimentNames();

// Builds run `name` for a twin (CHECKs the name). Contact runs place their obstacles from
// the twin's own rest postures.
MujocoRun MakeMujocoExperiment(const MujocoTwin& twin, const MujocoProtocolOptions& o,
                               const std::string& name);

// Simulates the named runs (threads in parallel) and writes, per run, DIR/NAME_log.csv
// (MujocoLogColumns), DIR/NAME_frames.csv, DIR/NAME_motive.csv (the same noisy frames as
// an OptiTrack Motive export: Y-up, mm, rigid bodies base, segment1.., for softdob_frames
// with DIR/rigid_bodies.yaml) and DIR/NAME_contacts.csv, plus DIR/model.yaml
// (the nominal model the observers use) and DIR/twin.xml (the MJCF); returns a summary
// (per run: samples, duration, wall and CPU seconds, real-time factor per CPU second,
// contacts, energy error).
// Throws InputError when a run diverges.
struct MujocoRunSummary {
  std::string name;
  int samples = 0, contacts = 0;
  double duration = 0.0, wall_seconds = 0.0, cpu_seconds = 0.0, realtime_factor = 0.0;
  double energy_error = 0.0;
};
std::vector<MujocoRunSummary> WriteMujocoExperiments(const MujocoTwin& twin,
                                                     const MujocoProtocolOptions& o,
                                                     const std::vector<std::string>& names,
                                                     const std::string& dir, int threads);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_MUJOCO_PROTOCOL_H_
