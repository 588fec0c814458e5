# The paper's figure 3 at its own circle length: case 3, big circles of 16
# revolutions × 62,500 samples (10⁶ per circle, as the paper's), nside 512,
# λ_T = 8192, f_knee alternating 0.5 / 1 Hz over the circles, tolerance 1e-6.
# K = 32 circles (3.2e7 samples, the paper's smallest K), the medium and fast
# polariser; the slow one is fig3_slow.yaml. M_BD, the a priori two-level
# (Z_S, one column per circle) and the a posteriori one (Z_D: Ritz values
# below ε_tol = 0.2 of an Arnoldi run). At most 2500 iterations: a run that
# stops there is reported as a plateau (its level and length). At most 2.2 GiB
# (2226 MiB measured); 46 minutes on 2 cores (2755 s when last run, at commit
# d65daed, 15-minute load 1.9). A larger machine adds K = 64 and 128
# (--set sweep.scan.circles.count=[32,64,128]: 5.4 / 11.2 GiB at K = 128).
name: fig3_paper_size_50hz
description: case 3 at the paper's circle length, K = 32, medium and fast polariser, BD / a priori / a posteriori (eps 0.2)
seed: 1
scan: {type: big_circles, nside: 512, circles: {count: 32, revolutions: 16, samples_per_revolution: 62500}}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 2500, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  scan.polariser: [medium, fast]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2, rank: 160}
