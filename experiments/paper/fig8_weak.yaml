# The paper's figures 8–10, weak scaling: a big-circle problem (case 3
# scaled as in fig3.yaml: K circles per process of 4 × 2048 samples, nside 128,
# λ_T = 512, f_knee alternating 0.5 / 1 Hz, fast polariser) solved with M_BD,
# a priori and a posteriori, growing with the processes (--weak K sets
# scan.circles.count = K × processes). Run it
# through scripts/scaling.sh (scripts/reproduce.sh does, with "1 2"):
#   scripts/scaling.sh --weak 64 experiments/paper/fig8_weak.yaml "1 2" results/scaling_fig8_weak
# On a cluster: more counts, --mpirun "srun", and longer circles for the
# paper's size (fig3.yaml says how).
# About 3 minutes for "1 2" on 2 cores.
name: fig8_weak
description: weak scaling, big circles (K per process), BD / a priori / a posteriori
scan: {type: big_circles, nside: 128, circles: {count: 128, revolutions: 4, samples_per_revolution: 2048}}
sky: {nside: 256}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 512}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2}
