# Demo 3, why 1/f noise makes small eigenvalues: the extreme eigenvalues of
# M_BD A (200 Arnoldi steps, output.spectrum_steps) on the demo-1 grid for
# white noise (f_knee = 0) and increasing knee frequencies. White noise makes
# N⁻¹ diagonal, so M_BD = A⁻¹ exactly and every eigenvalue is 1 (one
# iteration). The more of the noise power sits at low frequencies, the more
# sky patterns along the scan cost little in χ², and the smaller the smallest
# eigenvalues and the larger κ and the iteration count get.
# About 11 s on 2 cores (measured with time). See docs/tutorial.md, step 3.
name: demo3_fknee_spectrum
description: spectrum of M_BD A, white noise vs increasing f_knee
seed: 1
scan: {type: grid, nside: 128, grid: {lines: 64, passes: 4}}
sky: {nside: 128}
solver: {preconditioner: bd, lambda_t: 1024}
output: {spectrum_steps: 200}
sweep:
  noise.fknee_hz: [0, 0.1, 0.5, 1.0, 2.0]
