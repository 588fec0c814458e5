# Evidence for figure 3's paper-size verdict: does a longer Arnoldi run give
# the a posteriori coarse space Z_D what 500 steps do not (fig3.yaml:
# 1.03–1.07× over M_BD at K = 32)? The same noise-only Arnoldi run of 500
# and 1000 steps, its Ritz vectors below ε_tol = 0.2. (250 steps, and a
# tighter ε_tol of 0.05 at 1000 steps, gave the same 1.02× with dim Z 73 and
# 142 when last run at commit 3c5715d; they were dropped to keep the profile
# within 2 hours: add `- {preconditioner: two_level, coarse_space:
# a_posteriori, eps_tol: 0.2, krylov_steps: 250}` and the same with
# `eps_tol: 0.05, krylov_steps: 1000`.)
# K = 8 circles of 16 × 62,500 samples (8e6), nside 512, medium polariser,
# λ_T = 8192, tolerance 1e-6, at most 1300 iterations (M_BD reached 1e-4 at
# 1263, the Arnoldi runs at 1241: the gains are counted at the deepest level
# both runs reached, as in fig3_reuse.yaml). At most 1.2 GiB measured (check
# bounds it at 1.6 GiB: dim Z by the whole basis); 5 minutes on 2 cores (311 s when last run, at commit d65daed).
# A larger machine adds 2000 steps (about 3 GiB).
name: fig3_krylov_paper_size_50hz
description: a posteriori Z_D from Arnoldi runs of 500 and 1000 steps, ε_tol 0.2, K = 8, paper circle length
seed: 1
scan: {type: big_circles, polariser: medium, nside: 512, circles: {count: 8, revolutions: 16, samples_per_revolution: 62500}}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1300, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2, krylov_steps: 500}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.2, krylov_steps: 1000}
