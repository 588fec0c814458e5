# Issue 15, case 2: 64 small circles of 4 × 3906 samples (999,936 samples),
# medium polariser, f_knee 1 Hz, one stationary interval, so Z_S is the I
# monopole. Before the deflated start, the a priori solve (A-DEF1 from x₀ = 0)
# sat at 1.5e-5 after 2000 iterations while M_BD converged in 992; the
# default two-level solve must take at most 1.1× M_BD's iterations (735 here).
name: stall_small_circles
seed: 1
scan:
  type: small_circles
  polariser: medium
  circles: {count: 64}
noise: {fknee_hz: 1.0}
solver: {preconditioner: bd, coarse_space: a_priori, tolerance: 1.0e-6, max_iterations: 2000}
output: {plots: false}
sweep:
  solver.preconditioner: [bd, two_level]
