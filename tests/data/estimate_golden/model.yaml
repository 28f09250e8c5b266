name: paper_arm
units: SI (m, kg, s, N, Pa)
segments:
  - {rest_length: 0.109, radius: 0.02, mass: 0.135, elongation: true}
  - {rest_length: 0.109, radius: 0.02, mass: 0.135, elongation: true}
  - {rest_length: 0.109, radius: 0.02, mass: 0.135, elongation: true}
stiffness:
  diagonal: [4283.481774563592, 4283.481774563592, 4249.886325657435, 4203.3918157864755, 4203.3918157864755, 4189.696409863932, 4354.761694768935, 4354.761694768935, 4287.07268495616]
damping:
  diagonal: [475.4813070328766, 642.2441153004922, 491.08207040918103, 479.1365981231094, 811.9751034387319, 758.2627724356666, 320.0869899728958, 628.6040449686059, 475.9875805676129]
gravity: [0, 0, 9.81]
actuation:
  model: chambers
  moment_slope: 1.80682e-06
  gains: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
quadrature_points: 9
