# The paper's figure 6: the a posteriori two-level preconditioner with
# coarse spaces of different ranks, on case 2 (128 small circles,
# f_knee = 1 Hz): Z_D holds the Ritz vectors with Ritz values below
# ε_tol = 0.3 from a prior M_BD solve, capped at 4, 16 and 64 columns, and
# all of them (rank 0 = no cap). Paper's size (2e6 samples).
# About 6 minutes on 2 cores.
name: fig6
description: case 2, a posteriori with dim Z capped at 4, 16, 64 and uncapped
noise: {fknee_hz: 1.0}
scan: {type: small_circles}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3, rank: 4}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3, rank: 16}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3, rank: 64}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
