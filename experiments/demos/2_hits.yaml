# Demo 2, the scans: hit maps (samples per pixel) of the paper's three scanning
# strategies at a small size, nothing solved (mode: inputs). The grid
# (64 lines x 4 passes, 256,000 samples), 64 small circles of 7.5° radius
# (1 revolution of 3906 samples each, 249,984 samples) and 32 big circles of
# 30° radius (2 revolutions of 4096 samples, one stationary interval per
# circle, 262,144 samples), all at nside 128. Also writes the first row of N⁻¹
# for three knee frequencies and the CMB sky. About 5 s on 2 cores (time).
# See docs/tutorial.md, step 2.
name: demo2_hits
description: hit maps of the three scans
mode: inputs
seed: 1
sky: {nside: 128}
noise: {fknee_hz: [0.1, 1.0, 4.0]}   # one N⁻¹ row per value
solver: {lambda_t: 256}
sweep:
  scan:
    - {type: grid, nside: 128, grid: {lines: 64, passes: 4}}
    - {type: small_circles, nside: 128, circles: {count: 64, revolutions: 1}}
    - {type: big_circles, nside: 128, circles: {count: 32, revolutions: 2, samples_per_revolution: 4096}}
