# Demo 4, how deflation removes the small eigenvalues: on the demo-1 grid at
# f_knee = 1 Hz, the block-diagonal preconditioner against the two-level ones
# with the a priori coarse space (Z_S: here one column, the I monopole) and the
# a posteriori one (Z_D: Ritz vectors of M_BD A with Ritz value below 0.3 from
# a prior solve with another right-hand side). Convergence (convergence.png)
# and the extreme eigenvalues of M A (200 Arnoldi steps, spectrum.png).
# About 9 s on 2 cores (measured with time). See docs/tutorial.md, step 4.
name: demo4_deflation
description: BD vs two-level a priori vs a posteriori, f_knee = 1 Hz
seed: 1
scan: {type: grid, nside: 128, grid: {lines: 64, passes: 4}}
sky: {nside: 128}
noise: {fknee_hz: 1.0}
output: {spectrum_steps: 200}
sweep:
  solver:
    - {preconditioner: bd, lambda_t: 1024}
    - {preconditioner: two_level, coarse_space: a_priori, lambda_t: 1024}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3, lambda_t: 1024}
