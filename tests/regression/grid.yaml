# Regression benchmark: a small case-1 grid (32 lines x 4 passes x 1000
# samples = 128,000 samples, nside 64, I Q U, fast polariser, f_knee = 1 Hz,
# fixed seed), solved with M_BD and with the two-level preconditioners
# (A-DEF1: a priori Z_S, a posteriori Z_D from Arnoldi and from PCG's Lanczos
# coefficients). Iteration counts are compared with baseline.tsv.
name: regression_grid
seed: 7
scan: {type: grid, nside: 64, grid: {lines: 32, passes: 4}}
sky: {nside: 64}
noise: {fknee_hz: 1.0}
output: {plots: false}
sweep:
  solver:
    - {preconditioner: bd, lambda_t: 512}
    - {preconditioner: two_level, coarse_space: a_priori, lambda_t: 512}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3, lambda_t: 512}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3, lambda_t: 512}
