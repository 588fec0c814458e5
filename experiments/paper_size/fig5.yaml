# The paper's figure 5 in its regime: the a priori two-level preconditioner
# with a decreasing rank of Z_S, polarised (medium) and intensity only. The
# first K = 32 of 2048 consecutive big circles of 16 × 62,500 samples
# (3.2e7 samples) at 3°/s, nside 512, λ_T = 8192, f_knee 0.5 / 1 Hz,
# tolerance 1e-6. Ranks 32, 8 and 1: the paper's K, K/4 and 1 (its K = 1024
# panel shows 1024, 256, 64 and 1). The paper's K = 1024 needs a cluster
# (--set scan.circles.count=1024 with ranks [1024, 256, 64, 1]).
# About 3 minutes on 2 cores (183 s when last run, 2026-12-22, load 2.3).
name: fig5_paper_size
description: a priori with rank K, K/4 and 1 in the paper's regime, first 32 of 2048 circles at 3°/s, polarised and I only
seed: 1
scan:
  type: big_circles
  nside: 512
  sample_rate_hz: 1041.666667
  scan_speed_deg_s: 3
  circles: {count: 32, revolutions: 16, layout: consecutive, pattern_circles: 2048}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1500, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  scan.polariser: [medium, none]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 32}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 8}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 1}
