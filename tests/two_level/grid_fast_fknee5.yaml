# Issue 15, case 3: the grid with 129 lines and the fast polariser at 50 Hz,
# 1°/s, f_knee 5 Hz, one stationary interval (1,032,000 samples). Before the
# deflated start, the a priori solve (A-DEF1 or A-DEF2 from x₀ = 0) sat between
# 5e-3 and 8e-3 for 2000 iterations while M_BD converged in 688; the default
# two-level solve must take at most 1.1× M_BD's iterations.
name: stall_grid_fast
seed: 1
scan:
  type: grid
  polariser: fast
  nside: 256
  sample_rate_hz: 50
  scan_speed_deg_s: 1.0
  grid: {patch_deg: 20, lines: 129, passes: 8}
noise: {fknee_hz: 5.0}
sky: {nside: 256}
solver: {preconditioner: bd, coarse_space: a_priori, tolerance: 1.0e-6, lambda_t: 8192, max_iterations: 1000}
output: {plots: false}
sweep:
  solver.preconditioner: [bd, two_level]
