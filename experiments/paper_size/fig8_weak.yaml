# Figures 8–10 in the paper's regime, weak scaling: 16 circles per process
# (scripts/scaling.sh --weak 16 sets scan.circles.count = 16 × processes: the
# first 16 N of 2048 consecutive big circles), 16 × 62,500 samples a circle at
# 3°/s, nside 512, λ_T = 8192, medium polariser, f_knee 0.5 / 1 Hz. Each run
# stops after 100 iterations (fig8_strong.yaml says why). Its N-process
# problem that is the strong study's (2 × 16 = 32 circles on 2 processes) is
# taken from that study's journal (scripts/reproduce.sh passes scaling.sh
# --reuse). The same file serves a cluster (scripts/scaling_slurm.sh).
name: fig8_weak_paper_size
description: weak scaling in the paper's regime, 16 consecutive circles per process at 3°/s, BD / a priori / a posteriori, 100 iterations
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
