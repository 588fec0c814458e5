# The paper's a posteriori construction in its Monte-Carlo use (section 5.2):
# Z_D from the Lanczos vectors of a solve of a real right-hand side, applied to
# the next. Two noise realisations on the same A: the first is solved with
# M_BD and gives Z_D (a_posteriori_cg), the second is solved with the
# two-level preconditioner; beside it M_BD on both. The first K = 32 of 2048
# consecutive big circles of 16 × 62,500 samples at 3°/s, nside 512, medium
# polariser, λ_T = 8192, f_knee 0.5 / 1 Hz, tolerance 1e-6.
# About 1.5 minutes on 2 cores (94 s when last run, 2026-12-22, load 2.3).
name: fig3_reuse_paper_size
description: Z_D from the first solve's Lanczos vectors, applied to the second right-hand side, first 32 of 2048 circles at 3°/s
seed: 1
scan:
  type: big_circles
  polariser: medium
  nside: 512
  sample_rate_hz: 1041.666667
  scan_speed_deg_s: 3
  circles: {count: 32, revolutions: 16, layout: consecutive, pattern_circles: 2048}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0], realisations: 2}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1500, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.2}
