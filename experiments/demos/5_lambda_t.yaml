# Demo 5, what the band-limit λ_T trades: N⁻¹ keeps only the lags |k| <= λ_T
# of its Toeplitz rows. λ_T = 0 keeps the diagonal alone (white-noise weights:
# one iteration, but the 1/f noise is not down-weighted, so the map is noisy);
# longer bands weight the noise correctly and the map error drops to its GLS
# value, while the iterations grow. At 50 Hz and f_knee = 0.1 Hz the rows of
# the exact N⁻¹ decay like exp(−2π f_knee t_samp k), over about 80 samples,
# so the map stops improving once λ_T is several times that (here between 256
# and 1024). Demo-1 grid, BD.
# About 3 s on 2 cores (measured with time). See docs/tutorial.md, step 5.
name: demo5_lambda_t
description: iterations and map error vs the band-limit lambda_t, BD, f_knee = 0.1 Hz
seed: 1
scan: {type: grid, nside: 128, grid: {lines: 64, passes: 4}}
sky: {nside: 128}
noise: {fknee_hz: 0.1}
solver: {preconditioner: bd}
sweep:
  solver.lambda_t: [0, 4, 16, 64, 256, 1024, 4096]
