# The paper's figure 3 at its own size and in its regime: case 3, the first
# K = 32 of 2048 big circles scanned one after another (section 5.1: K = 32 …
# 2048 are "different lengths of the time domain data"), each circle 16
# revolutions × 62,500 samples (10⁶, as the paper's), nside 512, λ_T = 8192,
# f_knee alternating 0.5 / 1 Hz over the circles, tolerance 1e-6 (the paper's).
# The scan speed, which the paper does not give, is satellite-like: 3°/s along
# the 30° circles (a revolution a minute; 1041.7 Hz for 62,500 samples a
# revolution), where M_BD needs O(100) iterations as the paper says CMB solves
# do (scan_speed.yaml is the study behind the choice; experiments/paper_size_50hz/
# keeps the earlier 0.144°/s profile). Medium and fast polariser (slow:
# fig3_slow.yaml); M_BD, the a priori two-level preconditioner (Z_S, one column
# a circle), the a posteriori one from an Arnoldi run on a noise-only
# right-hand side (Z_D: Ritz values below ε_tol = 0.2, at most 500 steps), and
# the a posteriori one from a prior M_BD PCG solve of that right-hand side to
# a third of the tolerance (a_posteriori_cg: Z_D from a system already solved,
# the paper's construction). K = 128 is fig3_k128.yaml.
# About 5 minutes on 2 cores (291 s when last run, 2026-12-22, 15-minute load
# 2.5); check bounds its memory at 4.5 GiB.
name: fig3_paper_size
description: case 3 in the paper's regime, first 32 of 2048 circles at 3°/s, medium and fast polariser, BD / a priori / a posteriori (Arnoldi, prior PCG)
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
  scan.polariser: [medium, fast]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.2}
