# Figure 3's slow-polariser panel at the paper's circle length: the whole scan
# repeated 4 times, +45° each time, so K counts intervals (circle passes): 8
# circles × 4 repetitions = K = 32 intervals of 10⁶ samples (3.2e7 samples,
# the size of fig3.yaml's K = 32), nside 512, λ_T = 8192, f_knee alternating
# 0.5 / 1 Hz over the intervals, tolerance 1e-6, at most 1500 iterations (every
# run reached 1e-4 by 1446, none 1e-5 by 2500 when last capped there, so the gains
# are counted at 1e-4 either way; the cap keeps the profile within 2 hours).
# About 1.6 GiB; 13 minutes on 2 cores (779 s when last run, at commit
# d65daed, load 1.8). A larger machine adds the paper's
# 32 circles (128 intervals, 1.28e8 samples: --set scan.circles.count=32).
name: fig3_slow_paper_size_50hz
description: case 3 at the paper's circle length, slow polariser, 8 circles = K 32 intervals, BD / a priori / a posteriori
seed: 1
scan: {type: big_circles, polariser: slow, nside: 512, circles: {count: 8, revolutions: 16, samples_per_revolution: 62500}}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1500, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2, rank: 160}
