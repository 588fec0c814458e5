# Issue 15, case 1: a grid scan in total intensity, one stationary interval
# (512,000 samples, f_knee 2 Hz), so Z_S is the I monopole 1_I with A 1_I ≈ 0.
# Before the deflated start, A-DEF2 from x₀ = 0 stalled at 1e-3 here; the
# default two-level solve must take at most 1.1× M_BD's iterations.
name: stall_grid_intensity
seed: 1
scan:
  type: grid
  polariser: none
  nside: 256
  sample_rate_hz: 50
  scan_speed_deg_s: 1.0
  grid: {patch_deg: 20, lines: 128, passes: 4}
noise: {fknee_hz: 2.0}
sky: {nside: 256}
solver: {preconditioner: bd, coarse_space: a_priori, tolerance: 1.0e-6, lambda_t: 8192, max_iterations: 1000}
output: {plots: false}
sweep:
  solver.preconditioner: [bd, two_level]
