# The paper's figure 4: how the knee frequency sets the block-diagonal
# solver's plateau, and what the a posteriori two-level preconditioner
# (ε_tol = 0.3) recovers, on cases 1 (grid) and 2 (small circles), one
# stationary interval each, I Q U with the fast polariser, tolerance 1e-6.
# Paper's sizes (1e6 and 2e6 samples). About 12 minutes on 2 cores.
name: fig4
description: cases 1 and 2, f_knee = 0.25 ... 4 Hz, BD vs a posteriori (eps 0.3)
sweep:
  scan.type: [grid, small_circles]
  noise.fknee_hz: [0.25, 1.0, 4.0]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
