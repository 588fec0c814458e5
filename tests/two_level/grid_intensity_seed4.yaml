# Issue 28: tests/two_level/grid_intensity.yaml with seed 4 and the sky at the
# default nside 512. Z_S is the I monopole (coarse gain γ ≈ 1.1e5). Before the
# deflation guard (solver/deflation_guard.hpp), A-DEF2's Zᵀ r drifted to 3e-3
# and the defaults (float32 coarse storage) took 2785 iterations against
# M_BD's 405; the default two-level solve must take at most 1.1× M_BD's.
name: grid_intensity_seed4
seed: 4
scan:
  type: grid
  polariser: none
  nside: 256
  sample_rate_hz: 50
  scan_speed_deg_s: 1.0
  grid: {patch_deg: 20, lines: 128, passes: 4}
noise: {fknee_hz: 2.0}
sky: {nside: 512}
solver: {preconditioner: bd, coarse_space: a_priori, tolerance: 1.0e-6, lambda_t: 8192, max_iterations: 3000}
output: {plots: false}
sweep:
  solver.preconditioner: [bd, two_level]
