# Figure 3's slow-polariser panel in the paper's regime: the first 8 of 2048
# consecutive big circles, the whole scan repeated 4 times, +45° each time, so
# K counts intervals (circle passes): 8 circles × 4 repetitions = K = 32
# intervals of 10⁶ samples (3.2e7 samples, the size of fig3.yaml's K = 32),
# 3°/s, nside 512, λ_T = 8192, tolerance 1e-6. f_knee alternates 0.5 / 1 Hz
# from one circle to the next and from one repetition of a circle to the next
# (noise.fknee_cycle: circle_and_repetition), as the paper's slow polariser
# does (section 5.1). M_BD, a priori, and the two a posteriori spaces of fig3.yaml.
# About 2.5 minutes on 2 cores (146 s when last run, 2026-12-22, load 2.3).
name: fig3_slow_paper_size
description: case 3 in the paper's regime, slow polariser, first 8 of 2048 circles × 4 repetitions = K 32 intervals, BD / a priori / a posteriori
seed: 1
scan:
  type: big_circles
  polariser: slow
  nside: 512
  sample_rate_hz: 1041.666667
  scan_speed_deg_s: 3
  circles: {count: 8, revolutions: 16, layout: consecutive, pattern_circles: 2048}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0], fknee_cycle: circle_and_repetition}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1500, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.2}
