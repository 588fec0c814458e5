# A small export for the numpy test (NumpyReadsAnExport): noise off, so the
# TOD must equal P x, the input sky seen through the exported pointing.
name: numpy_export
seed: 3
scan: {nside: 32, grid: {lines: 24, passes: 2}}
sky: {nside: 32}
noise: {enabled: false}
solver: {lambda_t: 64}
