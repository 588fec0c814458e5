# Weak scaling: the problem grows with the processes (circles per process
# fixed by scripts/scaling.sh --weak K, which sets scan.circles.count = K × N):
#   scripts/scaling.sh --weak 8 experiments/scaling/weak.yaml "1 2"
name: scaling_weak
description: big circles, K circles per process, BD against a priori
scan: {type: big_circles}
noise: {fknee_hz: [0.5, 1.0]}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
