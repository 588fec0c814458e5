# Regression benchmark: total intensity (polariser none, one Stokes parameter)
# on small circles (32 circles x 2 revolutions x 2048 samples = 131,072
# samples, nside 64, f_knee = 1 Hz, fixed seed), a Monte-Carlo series of three
# realisations with a_posteriori_cg: the first solve with M_BD gives Z_D for the
# two after it. Iteration counts are compared with baseline.tsv.
name: regression_intensity
seed: 3
scan: {type: small_circles, polariser: none, nside: 64, circles: {count: 32, revolutions: 2, samples_per_revolution: 2048}}
sky: {nside: 64}
noise: {fknee_hz: 1.0, realisations: 3}
solver: {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3, lambda_t: 256}
output: {plots: false}
