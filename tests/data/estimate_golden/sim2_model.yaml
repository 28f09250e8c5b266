name: paper_simulation
units: SI (m, kg, s, N, Pa)
segments:
  - {rest_length: 0.1, radius: 0.1, mass: 0.1, elongation: false}
  - {rest_length: 0.1, radius: 0.1, mass: 0.1, elongation: false}
  - {rest_length: 0.1, radius: 0.1, mass: 0.1, elongation: false}
stiffness:
  diagonal: [3, 3, 3, 3, 3, 3]
damping:
  diagonal: [3, 3, 3, 3, 3, 3]
gravity: [0, 0, 9.81]
actuation:
  model: paired_torques
quadrature_points: 9
