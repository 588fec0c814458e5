# Demo 6, a focal plane: four detectors in one run (scan.detectors), each
# offset from the boresight, with its own polariser angle and, for one of
# them, four times the white noise. The demos' small grid (64 lines x 4
# passes, 256,000 samples a detector, nside 128, f_knee 1 Hz), solved with
# M_BD to 1e-8:
#   1. one detector with the fast polariser (the other demos' scan);
#   2. four detectors at 0°, 45°, 90°, 135° without modulation (polariser
#      fixed): their angles alone give Q and U;
#   3. the same four detectors with the fast polariser.
# One detector under the fixed polariser has nothing to solve (try
# --set sweep= --set scan.polariser=fixed). See docs/tutorial.md, step 6.
name: demo6_focal_plane
description: one detector against a focal plane of four
seed: 1
sky: {nside: 128}
noise: {fknee_hz: 1.0}
solver: {lambda_t: 1024, tolerance: 1.0e-8, max_iterations: 2000}
sweep:
  scan:
    - {type: grid, nside: 128, polariser: fast, grid: {lines: 64, passes: 4}}
    - type: grid
      nside: 128
      polariser: fixed
      grid: {lines: 64, passes: 4}
      detectors: &four
        - {offset_deg: [-0.2, -0.2], psi_deg: 0}
        - {offset_deg: [0.2, -0.2], psi_deg: 45}
        - {offset_deg: [-0.2, 0.2], psi_deg: 90, sigma2_k2: 3.52e-9}   # a noisy detector: 4 × σ²
        - {offset_deg: [0.2, 0.2], psi_deg: 135}
    - {type: grid, nside: 128, polariser: fast, grid: {lines: 64, passes: 4}, detectors: *four}
