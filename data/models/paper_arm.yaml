# The paper's physical arm (Sec. IV-B) as a nominal model: 3 segments of 135 g, 109 mm,
# radius 20 mm, three coordinates per segment (dx, dy, dL: the paper's damping has nine
# entries), 4 fluidic chambers per segment (12 inputs, u in Pa).
# Converted from the paper's units: stiffness 4.241 N/mm = 4241 N/m on every coordinate;
# damping [.48, .65, .48, .50, .84, .57, .34, .64, .49] N s/mm = x1000 N s/m;
# pressure slope 180.682 N mm/bar = 0.180682 N m / 1e5 Pa = 1.80682e-6 N m/Pa (bending
# moment per pressure; the generalised force is slope / radius, problems/robot_model.h).
name: paper_arm
units: SI (m, kg, s, N, Pa)
segments:
  - {rest_length: 0.109, radius: 0.02, mass: 0.135, elongation: true}
  - {rest_length: 0.109, radius: 0.02, mass: 0.135, elongation: true}
  - {rest_length: 0.109, radius: 0.02, mass: 0.135, elongation: true}
stiffness: {scalar: 4241}
damping: {diagonal: [480, 650, 480, 500, 840, 570, 340, 640, 490]}
gravity: [0, 0, 9.81]
actuation:
  model: chambers
  moment_slope: 1.80682e-6
# The MuJoCo twin's truth (problems/mujoco_twin.h); the observers ignore this section.
twin:
  links_per_segment: 10
  stiffness_gradient: 0.3      # base links stiffer, series compliance kept
  gain_spread: 0.04            # chamber gains off by a few percent (seeded)
  timestep: 0.005
  mocap_position_noise: 2.0e-4
  mocap_rotation_noise: 0.0034907   # 0.2 deg
  seed: 1
# The held-out evaluation protocol's ranges (problems/mujoco_protocol.h).
evaluation:
  input_max: 1.0e5           # Pa: chambers in [0, 100 kPa], the training pressure
  push_force: [0.3, 1.0]     # N, uniform
  pole_indentation: 0.004    # m past first touch
  settle_time: 8.0           # s: 4 / gamma at the paper's gamma0 = 0.5
