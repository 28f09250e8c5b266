# The paper's simulated robot (Sec. III-C): 3 segments of L0 = 0.1 m and 0.1 kg,
# K = D = 3 I, paired internal torques. The radius d and the direction of gravity are not
# given by the paper: d = 0.1 m, hanging arm (see problems/scenarios.h for why).
name: paper_simulation
units: SI (m, kg, s, N, Pa)
segments:
  - {rest_length: 0.1, radius: 0.1, mass: 0.1}
  - {rest_length: 0.1, radius: 0.1, mass: 0.1}
  - {rest_length: 0.1, radius: 0.1, mass: 0.1}
stiffness: {scalar: 3}        # N/m
damping: {scalar: 3}          # N s/m
gravity: [0, 0, 9.81]         # m/s^2, +z of the base frame: hanging
actuation:
  model: paired_torques       # u in N m, 2 per segment
