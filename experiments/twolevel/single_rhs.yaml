# One right-hand side, total time set-up included: M_BD against every
# two-level preconditioner on the paper's case 1 (grid, I Q U, fast polariser,
# f_knee = 1 Hz, tolerance 1e-6). The a posteriori spaces pay for a prior
# solve (Arnoldi, or PCG) on a second system; a_posteriori_restart harvests its
# Z_D from the first iterations of the solve itself; a_priori needs only the
# scan. docs/two_level.md, "A single right-hand side". About 1 minute on 2 cores.
name: twolevel_single_rhs
description: one right-hand side, case 1, total time with the set-up
noise: {fknee_hz: 1.0}
output: {plots: true}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3}
    - {preconditioner: two_level, coarse_space: a_posteriori_restart, eps_tol: 0.3, harvest_iterations: 50}
    - {preconditioner: two_level, coarse_space: a_posteriori_restart, eps_tol: 0.3, harvest_iterations: 100}
    - {preconditioner: two_level, coarse_space: a_posteriori_restart, eps_tol: 0.3, harvest_iterations: 200}
