# The regime map (docs/regime.md), big circles at the paper's circle length:
# 62,500 samples per revolution of a 30° circle (180° of sky), nside 512, so
# s = θ_pix · rate / speed ≈ 40 samples per pixel crossing at every rate. What
# the paper leaves open is the sampling rate, which sets the scan speed
# against f_knee: the (rate, speed) pairs keep the circle length and scale
# the speed with the rate (12.5 Hz at 0.036°/s … 200 Hz at 0.576°/s).
# f_knee 0.25 and 4 Hz: with the three speeds, pixels per knee period from
# 0.08 to 20. K = 4 circles × 4 revolutions (1e6 samples), one stationary
# interval per circle, fast and medium polariser (slow would be 4e6). 48
# runs, at most 1500 iterations, one thread; 38 minutes on this 2-core
# machine under a load of about 6.
name: regime_big_circles
description: big circles at the paper's circle length, gain over M_BD vs sampling rate (speed / f_knee), f_knee, polariser
seed: 1
scan:
  type: big_circles
  nside: 512
  circles: {count: 4, revolutions: 4, samples_per_revolution: 62500}
sky: {nside: 512}
solver: {tolerance: 1.0e-6, max_iterations: 1500, threads: 1}
sweep:
  zip:
    scan.sample_rate_hz:   [12.5, 50, 200]
    scan.scan_speed_deg_s: [0.036, 0.144, 0.576]
  noise.fknee_hz: [0.25, 4.0]
  scan.polariser: [fast, medium]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3}
