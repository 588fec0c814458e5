# The regime map (docs/regime.md), small circles (case 2's geometry, 16
# circles of radius 7.5° whose centres span 75° of the equator, 4 revolutions
# each, one stationary interval): the sweep of grid.yaml without its largest
# pair of points (s = 46: 200 Hz at 1°/s and 50 Hz at 0.25°/s), so that equal
# s is reached twice at s = 2.3, 5.7 and 23. The circle speed sets the samples
# per revolution, 360° · sin 7.5° · rate / speed (470 … 4,699). θ_pix = 0.229°
# at nside 256. 7 × 3 × 3 × 4 = 252 runs, 30k … 1.2M samples, one thread;
# 63 minutes on this 2-core machine under a load of 5–11.
name: regime_small_circles
description: small circles, gain of a priori and a posteriori over M_BD vs samples per crossing, f_knee, polariser
seed: 1
scan:
  type: small_circles
  nside: 256
  circles: {count: 16, revolutions: 4}
sky: {nside: 256}
solver: {tolerance: 1.0e-6, max_iterations: 3000, threads: 1}
sweep:
  zip:
    scan.sample_rate_hz:   [10, 25, 50, 100, 50, 50, 50]
    scan.scan_speed_deg_s: [1, 1, 1, 1, 5, 2, 0.5]
  noise.fknee_hz: [0.25, 1.0, 4.0]
  scan.polariser: [fast, medium, slow]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3}
