format: softdob-gp
version: 1
byte_order: little
kind: exact
input_dim: 2
output_dim: 2
num_samples: 4
kernel: se
mean: constant
num_inducing: 0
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
  - log_signal_variance: -2.9897329302100855
    log_length_scales: [-1.5835397933938529, 5.7916452032008037]
    log_noise_variance: -19.845493579880007
    log_marginal_likelihood: 0.63770948276132788
    jitter: 0
    Xt:
      rows: 2
      cols: 4
      data: !!binary "AAAAAAAAAACamZmZmZm5PwAAAAAAAOA/MzMzMzMz0z8AAAAAAADwP83MzMzMzOw/mpmZmZmZyT9mZmZmZmbmPw=="
    y:
      rows: 4
      cols: 1
      data: !!binary "AAAAAAAA8D9mZmZmZmb2P5qZmZmZmek/mpmZmZmZ8T8="
    L:
      rows: 4
      cols: 4
      data: !!binary "ac/75Si1zD/3BM6LJaGHP6OJNn63Wro+fvIUnGrbwT8AAAAAAAAAADkdaLNtq8w/BdlVnR2phz8/aBk1ZOqxPwAAAAAAAAAAAAAAAAAAAACi4dwgZ6vMP9aB78uhp2y/AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA7rPt4GacxD8="
    alpha:
      rows: 4
      cols: 1
      data: !!binary "PhA5GY5i57/htBbzW0QeQAKYyfyDFxbARuuXzBgC9b8="
    beta:
      rows: 1
      cols: 1
      data: !!binary "qEyhKaXu8D8="
  - log_signal_variance: -2.2301765248827281
    log_length_scales: [-0.08383833936375211, 5.8504876870521203]
    log_noise_variance: -27.832931556017932
    log_marginal_likelihood: 4.2726392354423961
    jitter: 0
    Xt:
      rows: 2
      cols: 4
      data: !!binary "AAAAAAAAAACamZmZmZm5PwAAAAAAAOA/MzMzMzMz0z8AAAAAAADwP83MzMzMzOw/mpmZmZmZyT9mZmZmZmbmPw=="
    y:
      rows: 4
      cols: 1
      data: !!binary "AAAAAAAA4D+amZmZmZnJP5qZmZmZmbm/mpmZmZmZ2T8="
    L:
      rows: 4
      cols: 4
      data: !!binary "4SUs+hb81D+rWVLb5BnSP5j9rL4sPMc/PnVHVIR+1D8AAAAAAAAAAFdtRMaTO8U/oo9XAUfxzz8ViDgmx4uxPwAAAAAAAAAAAAAAAAAAAAAtJh8pQ1+8P9f5/8EzdI2/AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA/o/xT889gD8="
    alpha:
      rows: 4
      cols: 1
      data: !!binary "Igcf77ttOsBEvJNhRTdDwKrw1dIesgBAyuD1awFjT0A="
    beta:
      rows: 1
      cols: 1
      data: !!binary "RtYrT65WyD8="
