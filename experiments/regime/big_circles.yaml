# The regime map (docs/regime.md), big circles at the paper's circle length:
# 62,500 samples per revolution of a 30° circle (180° of sky), nside 512, so
# s = θ_pix · rate / speed ≈ 40 samples per pixel crossing at every rate. What
# the paper leaves open is the scan speed, which sets the knee period against
# the pixels: the (rate, speed) pairs keep the circle length and scale the
# rate with the speed, from the 50 Hz profile's 0.144°/s to 6°/s (Planck's
# 1 rpm on its 85° circles), with 3°/s the paper-size profile's
# (experiments/paper_size/scan_speed.yaml). f_knee 0.25 and 4 Hz: pixels per
# knee period from 0.3 to 210. The first K = 4 of 2048 circles scanned one
# after another (layout: consecutive, as the paper's case 3) × 4 revolutions
# (1e6 samples), one stationary interval per circle, fast and medium polariser
# (slow would be 4e6). 64 runs, at most 1500 iterations, one thread; 17
# minutes on 2 cores beside another study (1008 s on 2026-12-22, load 2.6).
name: regime_big_circles
description: big circles at the paper's circle length, first 4 of 2048, gain over M_BD vs scan speed (0.144–6°/s), f_knee, polariser
seed: 1
scan:
  type: big_circles
  nside: 512
  circles: {count: 4, revolutions: 4, layout: consecutive, pattern_circles: 2048}
sky: {nside: 512}
solver: {tolerance: 1.0e-6, max_iterations: 1500, threads: 1}
sweep:
  zip:
    scan.sample_rate_hz:   [50, 347.222222, 1041.666667, 2083.333333]
    scan.scan_speed_deg_s: [0.144, 1, 3, 6]
  noise.fknee_hz: [0.25, 4.0]
  scan.polariser: [fast, medium]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3}
