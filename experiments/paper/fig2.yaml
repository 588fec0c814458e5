# The paper's figure 2: the inputs of the simulations. Hit maps of the three
# scans (case 3 scaled: 64 circles), the first row of N⁻¹ for several knee
# frequencies (diagonal left out, log scale) and the CMB temperature map at
# nside 512. Writes HEALPix FITS files (run<k>_hits.fits, sky.fits with I, Q, U)
# beside the PNGs (run<k>_hits.png, ninv_rows.png, sky_i.png). About 15 s.
name: fig2
description: hit maps, N^-1 rows and the CMB sky
mode: inputs
noise: {fknee_hz: [0.25, 1.0, 4.0]}   # one N⁻¹ row per value
solver: {lambda_t: 256}
sweep:
  scan:
    - {type: grid}
    - {type: small_circles}
    - {type: big_circles}
