gamma0: 10
pole: 10
desensitize: {enabled: true, weight: 10}
dynamic_force: {enabled: false, force_scale: 0.1}
quiet_input: {enabled: true, input_pole: 1, input_scale: 0.01, raise: 1}
