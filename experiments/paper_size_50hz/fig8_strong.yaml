# Figures 8–10 at the paper's circle length, strong scaling: K = 32 circles of
# 16 × 62,500 samples (3.2e7), nside 512, λ_T = 8192, medium polariser, the
# same problem on 1, 2, … processes (scripts/scaling.sh). Each run stops after
# 100 iterations: what scales is the set-up and the time per iteration, and
# the iterations to 1e-6 do not depend on the process count (tests/mpi), so a
# run's time to a tolerance is its set-up plus fig3.yaml's iterations times
# its time per iteration. With fig8_weak.yaml, 11 minutes on 1 and 2
# processes here (683 s when last run, at commit d65daed). The same file serves a cluster
# (scripts/scaling_slurm.sh).
name: fig8_strong_paper_size_50hz
description: strong scaling at the paper's circle length, K = 32, BD / a priori / a posteriori, 100 iterations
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
