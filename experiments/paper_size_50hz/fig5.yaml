# The paper's figure 5 at its circle length: the a priori two-level
# preconditioner with a decreasing rank of Z_S, polarised (medium) and
# intensity only. K = 32 circles of 16 × 62,500 samples (3.2e7 samples),
# nside 512, λ_T = 8192, tolerance 1e-6, at most 1400 iterations (M_BD reaches
# 1e-4 by 1354; the report compares the ranks at the deepest level all
# reached). Ranks 32, 8 and 1: the paper's K, K/4 and 1 (its K = 1024 panel
# shows 1024, 256, 64 and 1). FFTW_PATIENT plans, kept in
# results/fftw_patient.wisdom, as every study of this profile: about 1.5×
# faster per iteration than the default FFTW_ESTIMATE at this size. At most
# 1.6 GiB; 27 minutes on 2 cores (1620 s when last run, at commit d65daed,
# load 1.9). The
# paper's K = 1024 needs a cluster (--set scan.circles.count=1024 with ranks
# [1024, 256, 64, 1]).
name: fig5_paper_size_50hz
description: a priori with rank K, K/4 and 1 at the paper's circle length, K = 32, polarised and I only
seed: 1
scan: {type: big_circles, nside: 512, circles: {count: 32, revolutions: 16, samples_per_revolution: 62500}}
sky: {nside: 512}
noise: {fknee_hz: [0.5, 1.0]}
solver: {lambda_t: 8192, tolerance: 1.0e-6, max_iterations: 1400, fft_planning: patient, fft_wisdom: results/fftw_patient.wisdom}
output: {plots: true}
sweep:
  scan.polariser: [medium, none]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 32}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 8}
    - {preconditioner: two_level, coarse_space: a_priori, rank: 1}
