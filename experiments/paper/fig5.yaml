# The paper's figure 5: the a priori two-level preconditioner with a
# decreasing rank of Z_S (stationary intervals merged into fewer groups),
# against M_BD, on big circles with the medium polariser (the paper's
# "polarisation case 2") and in total intensity (polariser none).
# Scaled: K = 128 circles (paper 1024) of 4 × 2048 samples at nside 128,
# λ_T = 512, f_knee alternating 0.5 / 1 Hz. About 4 minutes on 2 cores.
name: fig5
description: big circles K = 128, a priori with rank 128 ... 1, polarised and I-only
scan: {type: big_circles, nside: 128, circles: {count: 128, revolutions: 4, samples_per_revolution: 2048}}
sky: {nside: 256}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 512}
sweep:
  scan.polariser: [medium, none]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 128}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 32}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 8}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 1}
