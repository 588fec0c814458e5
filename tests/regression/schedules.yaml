# Regression benchmark: the medium and slow polariser schedules on the small
# grid of grid.yaml (slow repeats the scan 4 times: 512,000 samples), fixed
# seed, M_BD and the a posteriori two-level preconditioner (PCG Lanczos
# coefficients of a prior solve). Iteration counts are compared with baseline.tsv.
name: regression_schedules
seed: 5
scan: {type: grid, nside: 64, grid: {lines: 32, passes: 4}}
sky: {nside: 64}
noise: {fknee_hz: 1.0}
solver: {coarse_space: a_posteriori_cg, eps_tol: 0.3, lambda_t: 512}
output: {plots: false}
sweep:
  scan.polariser: [medium, slow]
  solver.preconditioner: [bd, two_level]
