# A soft arm for held-out evaluation (issue 16): silicone-like, three segments of 100 mm,
# radius 15 mm, 30 g each, mounted horizontally (gravity along -x of the base frame S_0,
# the arm pointing along +z), so it sags visibly under its own weight; driven by paired
# internal torques (u in N m: two per segment, about the local x and y axes, like tendon
# pairs or a pair of antagonistic chambers per axis).
# Bending stiffness EI = 0.02 N m^2 (the paper's arm: 4241 N/m * (0.02 m)^2 * 0.109 m =
# 0.185 N m^2, about 9x stiffer): K = EI / (d^2 L0) = 0.02 / (0.015^2 * 0.1) = 889 N/m.
# Damping: Kelvin-Voigt retardation time eta = D / K = 0.03 s, D = 26.7 N s/m, which gives
# the first bending mode (about 1.7 Hz) a damping ratio of 0.13 (log decrement of the sag
# transient, MujocoTwin.SoftArmIsLightlyDamped in
# tests/problems/mujoco_twin_test.cc); the paper's arm has eta = 0.08-0.2 s and is
# overdamped.
name: soft_arm
units: SI (m, kg, s, N, N m)
segments:
  - {rest_length: 0.1, radius: 0.015, mass: 0.03, elongation: false}
  - {rest_length: 0.1, radius: 0.015, mass: 0.03, elongation: false}
  - {rest_length: 0.1, radius: 0.015, mass: 0.03, elongation: false}
stiffness: {scalar: 889}
damping: {scalar: 26.7}
gravity: [-9.81, 0, 0]
actuation:
  model: paired_torques
# The MuJoCo twin's truth (problems/mujoco_twin.h); the observers ignore this section.
twin:
  links_per_segment: 10
  stiffness_gradient: 0.3      # base links stiffer (a tapered arm), series compliance kept
  timestep: 0.005
  mocap_position_noise: 2.0e-4
  mocap_rotation_noise: 0.0034907   # 0.2 deg
  seed: 11
# The held-out evaluation protocol's ranges (problems/mujoco_protocol.h).
evaluation:
  input_max: 0.06            # N m: torques in [-0.06, 0.06], bends of up to ~0.3 rad a segment
  push_force: [0.05, 0.2]    # N, uniform (0.2 N at the tip deflects it ~9 cm)
  pole_indentation: 0.02     # m past first touch (the arm yields: ~2 N/m at the tip)
  settle_time: 8.0           # s
