# Beside the paper's figure 3: does the scaled case 3 reach the paper's regime
# when its circles get longer? K = 32 big circles, medium polariser, 4
# revolutions of 2048 … 16384 samples each (the paper's circles have 62,500 a
# revolution), M_BD against the a priori and a posteriori (ε_tol = 0.2)
# two-level preconditioners. The report (figure 3's section) quotes it as
# evidence for figure 3's verdict. About 4 minutes on 2 cores.
name: fig3_length
description: big circles K = 32, medium polariser, circle length 2048 ... 16384 samples a revolution
scan: {type: big_circles, polariser: medium, nside: 128, circles: {count: 32, revolutions: 4}}
sky: {nside: 256}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 512, max_iterations: 2000}
sweep:
  scan.circles.samples_per_revolution: [2048, 4096, 8192, 16384]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2}
