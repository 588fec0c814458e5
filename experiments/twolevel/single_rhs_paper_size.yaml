# One right-hand side at the paper's size of case 3 (its figure 3 regime):
# K = 32 big circles of 16 revolutions × 62,500 samples (3.2e7 samples),
# nside 512, medium polariser, f_knee alternating 0.5 / 1 Hz over the circles,
# λ_T = 8192, tolerance 1e-6, at most 3000 iterations. M_BD against the a
# priori two-level solve (Z_S, one column per circle, deflated start) and the
# harvest-and-restart one. About 2.4 GiB; 30–40 minutes on 2 cores (2 threads).
# docs/two_level.md, "A single right-hand side".
name: twolevel_single_rhs_paper_size
description: one right-hand side, case 3 at the paper's size (K = 32), total time with the set-up
seed: 1
scan: {type: big_circles, polariser: medium, nside: 512, circles: {count: 32, revolutions: 16, samples_per_revolution: 62500}}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 3000, threads: 2}
output: {plots: true}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori_restart, harvest_iterations: 300}
