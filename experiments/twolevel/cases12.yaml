# Issue 4's figures: the block-diagonal preconditioner against the two-level
# ones on the paper's cases 1 (grid) and 2 (small circles), I Q U, fast
# polariser, f_knee = 1 Hz, tolerance 1e-6. Each run also reports its map's
# distance to a reference solve converged to 1e-10 (ref_err_uk).
# About 4 minutes on 2 cores.
name: twolevel_cases12
description: BD vs a priori vs a posteriori, cases 1 and 2, f_knee = 1 Hz
noise: {fknee_hz: 1.0}
sweep:
  scan.type: [grid, small_circles]
  solver:
    - {preconditioner: bd, reference_tolerance: 1.0e-10}
    - {preconditioner: two_level, coarse_space: a_priori, reference_tolerance: 1.0e-10}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3, reference_tolerance: 1.0e-10}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3, reference_tolerance: 1.0e-10}
