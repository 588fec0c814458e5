# Regression benchmark: a small big-circle scan with one stationary interval
# per circle (16 circles x 2 revolutions x 2048 samples = 65,536 samples,
# nside 64, knee frequencies alternating 0.5 / 1 Hz, fixed seed), so that the
# a priori coarse space has 16 columns; M_BD, a priori (full rank and rank 4)
# and a posteriori with A-DEF2. Iteration counts are compared with baseline.tsv.
name: regression_circles
seed: 11
scan: {type: big_circles, nside: 64, circles: {count: 16, revolutions: 2, samples_per_revolution: 2048}}
sky: {nside: 64}
noise: {fknee_hz: [0.5, 1.0]}
output: {plots: false}
sweep:
  solver:
    - {preconditioner: bd, lambda_t: 256}
    - {preconditioner: two_level, coarse_space: a_priori, lambda_t: 256}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 4, lambda_t: 256}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3, variant: adef2, lambda_t: 256}
