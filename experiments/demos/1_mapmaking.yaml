# Demo 1, the map-making problem: a small grid scan (case 1 scaled down:
# 64 lines x 4 passes x 1000 samples = 256,000 samples on a 20°x20° patch,
# nside 128, I Q U, fast polariser, 1/f noise with f_knee = 1 Hz), solved with
# the block-diagonal preconditioner. With output.maps it writes the solved map
# (run1_map.fits) and, with output.plots, three PNGs of I: the input sky at the
# solved pixels, the solved map and their difference (the noise left in the
# map). About 5 s on 2 cores (measured with time). See docs/tutorial.md, step 1.
name: demo1_mapmaking
description: small grid scan, input sky vs solved map
seed: 1
scan: {type: grid, nside: 128, grid: {lines: 64, passes: 4}}
sky: {nside: 128}
noise: {fknee_hz: 1.0}
solver: {preconditioner: bd, lambda_t: 1024}
output: {maps: true}
