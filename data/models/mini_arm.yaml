# A third arm for held-out evaluation, unlike the other two: four short, light pneumatic
# segments (70 mm, radius 12 mm, 10 g each) that elongate, mounted horizontally with
# gravity along -y of the base frame S_0 (the arm pointing along +z), 4 chambers per
# segment (16 inputs, u in Pa), 12 coordinates (dx, dy, dL per segment).
# Bending stiffness EI = 0.015 N m^2 (the soft arm's is 0.02, the paper arm's 0.185):
# K = EI / (d^2 L0) = 0.015 / (0.012^2 * 0.07) = 1488 N/m, rounded to 1500 on every
# coordinate (so EA = K L0 = 105 N along the axis). Kelvin-Voigt retardation eta = D / K =
# 0.04 s, D = 60 N s/m. The first bending mode is near 2.3 Hz (the soft arm's 1.7 Hz).
# Chambers: 50 kPa bends a segment by about 0.3 rad: moment M = 0.3 EI / L0 = 0.064 N m, so
# the slope is 0.064 / 5e4 = 1.3e-6 N m/Pa; the same pressure lengthens it by ~3.6 mm.
# Chosen before any detection rule was designed on it, and never used to design one.
name: mini_arm
units: SI (m, kg, s, N, Pa)
segments:
  - {rest_length: 0.07, radius: 0.012, mass: 0.01, elongation: true}
  - {rest_length: 0.07, radius: 0.012, mass: 0.01, elongation: true}
  - {rest_length: 0.07, radius: 0.012, mass: 0.01, elongation: true}
  - {rest_length: 0.07, radius: 0.012, mass: 0.01, elongation: true}
stiffness: {scalar: 1500}
damping: {scalar: 60}
gravity: [0, -9.81, 0]
actuation:
  model: chambers
  moment_slope: 1.3e-6
# The MuJoCo twin's truth (problems/mujoco_twin.h); the observers ignore this section.
twin:
  links_per_segment: 8
  stiffness_gradient: 0.3      # base links stiffer, series compliance kept
  gain_spread: 0.06            # chamber gains off by a few percent (seeded)
  timestep: 0.005
  mocap_position_noise: 2.0e-4
  mocap_rotation_noise: 0.0034907   # 0.2 deg
  seed: 21
# The held-out evaluation protocol's ranges (problems/mujoco_protocol.h).
evaluation:
  input_max: 5.0e4           # Pa: chambers in [0, 50 kPa]
  push_force: [0.03, 0.12]   # N, uniform (0.1 N at the tip deflects it ~5 cm)
  pole_indentation: 0.015    # m past first touch
  settle_time: 8.0           # s
