# The scan speed, a parameter the paper leaves open (section 5.1 gives the
# circle length, 10⁶ samples, and calls case 3 "satellite-like", but no
# sampling rate): M_BD's iterations and the map error against the speed along
# the circle, at the paper's circle length and with the samples a revolution
# fixed (16 revolutions × 62,500; a 30° circle is 180° long, so the sampling
# rate is 62,500 × speed / 180°). The first 8 of the 2048 consecutive circles
# (layout: consecutive), nside 512, medium polariser, f_knee alternating
# 0.5 / 1 Hz over the circles, λ_T = 8192, tolerance 1e-6. 0.144°/s is the
# 50 Hz profile (experiments/paper_size_50hz/); 1 rpm, Planck's spin, is 6°/s
# on its 85° circles. M_BD and the a priori two-level preconditioner at each
# speed: where M_BD needs O(100) iterations, as the paper says CMB solves do
# (appendix A), the scan is satellite-like. About 5 minutes on 2 cores (307 s
# when last run, 2026-12-22, 15-minute load 2.6).
name: scan_speed_paper_size
description: M_BD and a priori against the scan speed (0.1–6°/s) at the paper's circle length, first 8 of 2048 circles
seed: 1
scan:
  type: big_circles
  polariser: medium
  nside: 512
  circles: {count: 8, revolutions: 16, layout: consecutive, pattern_circles: 2048}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 5000, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  zip:
    scan.scan_speed_deg_s: [0.1, 0.3, 1, 3, 6]
    scan.sample_rate_hz: [34.722222, 104.166667, 347.222222, 1041.666667, 2083.333333]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
