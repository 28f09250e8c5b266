# softdob gains file (estimation/gains_io.h); SI units.
# schedule: gamma0 = 1.21153 1/s, p = 3.41995 1/s; eq. (12) desensitize w = 3.16228 s^2/m; dynamic force f_ref = 0.1 N; quiet input a = 1.41421 1/s, u_ref = 19764.2, raise = 0.547723; motion boost v_ref = 0.01 m/s, boost = 0.547723 (a = 1.41421 1/s, u_ref = 19764.2)
gamma0: 1.2115276586285886    # 1/s
pole: 3.4199518933533941    # 1/s
desensitize: {enabled: true, weight: 3.1622776601683795}    # s^2/m
dynamic_force: {enabled: true, force_scale: 0.10000000000000001}    # N
quiet_input: {enabled: true, input_pole: 1.4142135623730951, input_scale: 19764.235376052362, raise: 0.54772255750516619}    # 1/s, units of u, 1
motion_boost: {enabled: true, velocity_scale: 0.01, boost: 0.54772255750516619}    # m/s, 1 (uses quiet_input's input_pole and input_scale)
