format: softdob-gp
version: 1
byte_order: little
kind: sparse
input_dim: 1
output_dim: 1
num_samples: 4
kernel: matern52
mean: linear
num_inducing: 2
inducing_seed: 1
jitter:
  initial_relative: 1e-10
  growth: 10
  max_tries: 5
fit:
  restarts: 1
  seed: 1
  restart_spread: 2
  max_iterations: 200
  function_tolerance: 2.1999999999999998e-09
  gradient_tolerance: 1.0000000000000001e-05
  parameter_tolerance: 1e-10
  bound_penalty: 1
  num_threads: 1
outputs:
  - log_signal_variance: -15.509046887301839
    log_length_scales: [-7.9219730285225083]
    log_noise_variance: -3.1752768120701171
    log_marginal_likelihood: 0.67472122535916224
    jitter: 0
    yty: 4.8100000000000005
    trace_q: 3.6773630918822373e-07
    Zt:
      rows: 1
      cols: 2
      data: !!binary "AAAAAAAAAAAAAAAAAADgPw=="
    Xt:
      rows: 1
      cols: 4
      data: !!binary "AAAAAAAAAAAAAAAAAADgPwAAAAAAAPA/mpmZmZmZyT8="
    y:
      rows: 4
      cols: 1
      data: !!binary "AAAAAAAA8D9mZmZmZmb2P5qZmZmZmek/mpmZmZmZ8T8="
    Lm:
      rows: 2
      cols: 2
      data: !!binary "U5v+iQsaPD8TVj9PTTeVAF7+VAc1VAIAU5v+iQsaPD8="
    LB:
      rows: 2
      cols: 2
      data: !!binary "ZjyjTgIA8D8UcDAjod4rAAAAAAAAAAAAZjyjTgIA8D8="
    C:
      rows: 2
      cols: 2
      data: !!binary "e/jiSO/uN0BkfDexAth0gGR8N7EC2HSAe/jiSO/uN0A="
    AH:
      rows: 2
      cols: 2
      data: !!binary "VJv+iQsaPD9Um/6JCxo8P1dmI0gWB7gAVJv+iQsaLD8="
    Ay:
      rows: 2
      cols: 1
      data: !!binary "VJv+iQsaPD/un5jg1KtDPw=="
    Hty:
      rows: 2
      cols: 1
      data: !!binary "MzMzMzMzEUCF61G4HoX7Pw=="
    HtH:
      rows: 2
      cols: 2
      data: !!binary "AAAAAAAAEEAzMzMzMzP7PzMzMzMzM/s/pHA9Ctej9D8="
    w:
      rows: 2
      cols: 1
      data: !!binary "uEmuTDzGDcC/oPYcmjwgQA=="
    beta:
      rows: 2
      cols: 1
      data: !!binary "Xf3umfR88j/qO95sLT/Ivw=="
