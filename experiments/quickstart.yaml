# The main job of the README: the paper's case 1 (a 20°×20° grid scan, I, Q, U,
# fast polariser, 1/f noise, CMB sky) solved with the block-diagonal
# preconditioner for two knee frequencies. About 20 s on 2 cores.
name: quickstart
description: grid scan, IQU, BD-preconditioned CG for two knee frequencies
seed: 1
scan:
  type: grid
  polariser: fast
  nside: 256
  sample_rate_hz: 50
  scan_speed_deg_s: 1.0
  grid: {patch_deg: 20, lines: 128, passes: 8}
noise:
  sigma2_k2: 8.8e-10
  fknee_hz: 1.0
sky:
  cl_file: data/FFP10_wdipole_lensedCls.dat
  nside: 512
  fwhm_arcmin: 10
solver:
  preconditioner: bd
  tolerance: 1.0e-6
  lambda_t: 8192
sweep:
  noise.fknee_hz: [0.5, 1.0]
