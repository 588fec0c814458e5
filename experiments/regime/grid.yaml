# The regime map (docs/regime.md), grid scan (case 1's geometry on a 10°
# patch): where the two-level preconditioners gain over M_BD, swept over
# the samples per pixel crossing s = θ_pix · rate / speed, the knee frequency
# and the polariser schedule. The (rate, speed) pairs form two series:
#   rate series, 1°/s at 10 … 200 Hz: s grows, degrees per knee period fixed;
#   speed series, 50 Hz at 5 … 0.25°/s: s grows, samples per knee period fixed;
# so equal s is reached twice, with different speed / f_knee and rate / f_knee,
# and the map tells which of the three governs the gain. θ_pix = 0.229° at
# nside 256. 9 × 3 × 3 × 4 = 324 runs, 51k … 4M samples, one thread.
# 33 minutes on this 2-core machine under a load of about 5 (1991 s).
name: regime_grid
description: grid, gain of a priori and a posteriori over M_BD vs samples per crossing, f_knee, polariser
seed: 1
scan:
  type: grid
  nside: 256
  grid: {patch_deg: 10, lines: 64, passes: 8}
sky: {nside: 256}
solver: {tolerance: 1.0e-6, max_iterations: 3000, threads: 1}
sweep:
  zip:
    scan.sample_rate_hz:   [10, 25, 50, 100, 200, 50, 50, 50, 50]
    scan.scan_speed_deg_s: [1, 1, 1, 1, 1, 5, 2, 0.5, 0.25]
  noise.fknee_hz: [0.25, 1.0, 4.0]
  scan.polariser: [fast, medium, slow]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3}
