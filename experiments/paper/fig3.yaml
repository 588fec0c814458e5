# The paper's figure 3: convergence on case 3 (big circles) for the three
# polariser schedules and a growing number of stationary intervals K, with
# M_BD, the a priori two-level (Z_S, one column per interval) and the
# a posteriori one (Z_D: Ritz values below ε_tol = 0.2 from a prior solve).
# f_knee alternates 0.5 / 1 Hz over the intervals (circles; with the slow
# polariser, the four repetitions), tolerance 1e-6.
# Scaled: K = 16 … 128 circles (paper 32 … 2048) of 4 × 2048 samples at
# nside 128, λ_T = 512 (the intervals are 8192 samples, 2048 with the slow
# polariser). The paper's size: --set scan.nside=512 --set
# scan.circles.samples_per_revolution=62500 --set scan.circles.revolutions=16
# --set solver.lambda_t=8192 and K up to 2048 (a cluster).
# About 15 minutes on 2 cores.
name: fig3
description: case 3 scaled, three polariser schedules, K = 16 ... 128, BD / a priori / a posteriori (eps 0.2)
scan: {type: big_circles, nside: 128, circles: {revolutions: 4, samples_per_revolution: 2048}}
sky: {nside: 256}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 512}
sweep:
  scan.polariser: [fast, medium, slow]
  scan.circles.count: [16, 32, 64, 128]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2}
