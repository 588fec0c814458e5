# The paper's table 1: the size of each case, counted from the scans without
# allocating any TOD (mode: sizes), beside the paper's figures. Case 3 is at
# its full size: 2048 circles × 16 revolutions × 62,500 samples = 2.048e9
# samples at nside 512 (counting its pixels takes a few seconds). Writes
# results/table1/table1.tsv.
name: table1
description: problem sizes of the paper's three cases
mode: sizes
sweep:
  scan:
    - {type: grid}
    - {type: small_circles}
    - {type: big_circles, nside: 512, circles: {count: 2048, samples_per_revolution: 62500}}
