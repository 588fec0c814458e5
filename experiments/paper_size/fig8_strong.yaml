# Figures 8–10 in the paper's regime, strong scaling: the first K = 32 of 2048
# consecutive big circles of 16 × 62,500 samples (3.2e7) at 3°/s, nside 512,
# λ_T = 8192, medium polariser, f_knee 0.5 / 1 Hz, the same problem on 1, 2, …
# processes (scripts/scaling.sh). Each run stops after 100 iterations: what
# scales is the set-up and the time per iteration, and the iterations to 1e-6
# do not depend on the process count (tests/mpi), so a run's time to a
# tolerance is its set-up plus fig3.yaml's iterations times its time per
# iteration. The same file serves a cluster (scripts/scaling_slurm.sh).
name: fig8_strong_paper_size
description: strong scaling in the paper's regime, first 32 of 2048 circles at 3°/s, BD / a priori / a posteriori, 100 iterations
seed: 1
scan:
  type: big_circles
  polariser: medium
  nside: 512
  sample_rate_hz: 1041.666667
  scan_speed_deg_s: 3
  circles: {count: 32, revolutions: 16, layout: consecutive, pattern_circles: 2048}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 100, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: false}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2}
