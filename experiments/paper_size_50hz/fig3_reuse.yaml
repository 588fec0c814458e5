# Evidence for figure 3's paper-size verdict: what an a posteriori coarse space
# buys when it comes from a solve of the real right-hand side, as the paper's
# does ("Ritz vectors of an earlier solve"), instead of fig3.yaml's Arnoldi
# run of 500 steps (solver.krylov_steps) on a noise-only right-hand side.
# Two noise realisations on the same A: the first is
# solved with M_BD and its Lanczos vectors give Z_D (a_posteriori_cg); the
# second is solved with the two-level preconditioner. Beside it M_BD on both
# (fig3_krylov.yaml has this problem's a priori and Arnoldi runs). K = 8 circles of 16 × 62,500 samples (8e6),
# nside 512, medium polariser, λ_T = 8192, tolerance 1e-6, at most 1500
# iterations (1e-4 is reached by then: the gains are counted there). About
# 4 minutes on 2 cores (255 s when last run, at commit d65daed).
name: fig3_reuse_paper_size_50hz
description: Z_D from the first solve's Lanczos vectors, applied to the second right-hand side, K = 8, paper circle length
seed: 1
scan: {type: big_circles, polariser: medium, nside: 512, circles: {count: 8, revolutions: 16, samples_per_revolution: 62500}}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0], realisations: 2}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1500, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.2, rank: 480}
