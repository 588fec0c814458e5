# Figure 3 one step further along the paper's K axis: the first K = 128 of
# 2048 consecutive big circles (1.28e8 samples, 4× fig3.yaml's K = 32), the
# medium polariser, in the same satellite-like regime (3°/s, 16 revolutions ×
# 62,500 samples a circle, nside 512, λ_T = 8192, f_knee 0.5 / 1 Hz,
# tolerance 1e-6). At most 1000 iterations, which also bounds the prior PCG
# solve's Lanczos basis that a_posteriori_cg holds (check's estimate takes the
# whole basis). The paper's K = 512 … 2048 need a larger machine
# (--set scan.circles.count=512: about 4× the memory of this file's runs).
# About 15 minutes on 2 cores (853 s when last run, 2026-12-22, 15-minute
# load 2.5); check bounds its memory at 12 GiB.
name: fig3_k128_paper_size
description: case 3 in the paper's regime, first 128 of 2048 circles at 3°/s, medium polariser, BD / a priori / a posteriori (Arnoldi, prior PCG)
seed: 1
scan:
  type: big_circles
  polariser: medium
  nside: 512
  sample_rate_hz: 1041.666667
  scan_speed_deg_s: 3
  circles: {count: 128, revolutions: 16, layout: consecutive, pattern_circles: 2048}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1000, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.2}
