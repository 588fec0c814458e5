# Figures 8–10 at the paper's circle length, weak scaling: 16 circles of
# 16 × 62,500 samples per process (scripts/scaling.sh --weak 16 sets
# scan.circles.count = 16 × processes), nside 512, λ_T = 8192, medium
# polariser. Each run stops after 100 iterations (fig8_strong.yaml says why).
# Its N-process problem that is the strong study's (2 × 16 = 32 circles on 2
# processes) is taken from that study's journal (scripts/reproduce.sh passes
# scaling.sh --reuse). The same file serves a cluster (scripts/scaling_slurm.sh).
name: fig8_weak_paper_size_50hz
description: weak scaling at the paper's circle length, 16 circles per process, BD / a priori / a posteriori, 100 iterations
seed: 1
scan: {type: big_circles, polariser: medium, nside: 512, circles: {count: 32, revolutions: 16, samples_per_revolution: 62500}}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 100, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: false}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2, rank: 160}
