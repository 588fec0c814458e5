# Issue 32's Monte-Carlo series at the paper's size: 16 noise realisations of
# one scan (same A, 16 right-hand sides), the problem of fig3_reuse.yaml (the
# first K = 32 of 2048 consecutive big circles of 16 × 62,500 samples at
# 3°/s, nside 512, medium polariser, λ_T = 8192, f_knee 0.5 / 1 Hz,
# tolerance 1e-6). Three series: M_BD for every realisation; a_posteriori_cg
# (M_BD for the first, Z_D from its Lanczos vectors for the other 15); and
# the same with Z_D refined by the next four solves' directions
# (solver.refine_solves). runs.tsv has the iterations and solve time of each
# realisation and its map error; the wall time of a series is its
# total_time_s. About 25 minutes on 2 cores.
name: monte_carlo_paper_size
description: 16 realisations on the first 32 of 2048 circles at 3°/s, M_BD against Z_D from the first solve
seed: 1
scan:
  type: big_circles
  polariser: medium
  nside: 512
  sample_rate_hz: 1041.666667
  scan_speed_deg_s: 3
  circles: {count: 32, revolutions: 16, layout: consecutive, pattern_circles: 2048}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0], realisations: 16}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1500, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: false}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.2}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.2, refine_solves: 4}
