# Issue 28: 4 big circles of 8192 samples, one stationary interval, nside 64
# (993 pixels, I only), f_knee 3.46 Hz. M_BD takes about 1340 iterations, so
# the first-PCG a posteriori space keeps 536 Ritz values below 0.2, with
# Lanczos' ghost copies among them: before the coarse space was made
# orthonormal (solver/coarse_basis.hpp), E was nearly singular, and the
# deflation guard could not bring ‖Qᵀr‖/‖r‖ below 1.2e-4. The default solve
# must take at most 1.1× M_BD's iterations with the drift held below 1e-8.
name: ghost_ritz_vectors
seed: 126
scan:
  type: big_circles
  polariser: none
  nside: 64
  circles: {count: 4, revolutions: 1, samples_per_revolution: 8192, interval_per_circle: false}
noise: {fknee_hz: 3.459}
sky: {nside: 64}
solver: {preconditioner: bd, coarse_space: a_posteriori_cg, tolerance: 1.0e-6, lambda_t: 512, max_iterations: 3000}
output: {plots: false}
sweep:
  solver.preconditioner: [bd, two_level]
