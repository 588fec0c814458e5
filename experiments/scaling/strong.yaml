# Strong scaling (paper figures 8–10): a fixed big-circle problem shared out
# over more and more processes. Run it with scripts/scaling.sh:
#   scripts/scaling.sh experiments/scaling/strong.yaml "1 2"          (this machine)
#   scripts/scaling.sh experiments/scaling/strong.yaml "1 2 4 8 16"   (16 cores)
# The paper's strong scaling used 1024 circles: --set scan.circles.count=1024
# and more samples per revolution on a cluster.
name: scaling_strong
description: big circles (64), BD against a posteriori (PCG Lanczos, rank 32), 2 right-hand sides
scan: {type: big_circles}
noise: {fknee_hz: [0.5, 1.0], realisations: 2}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3, rank: 32}
