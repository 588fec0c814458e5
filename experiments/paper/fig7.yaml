# The paper's figure 7 and the map-quality side of appendix D: convergence
# against the half bandwidth λ_T of N⁻¹ = 2^10 … 2^19 with the three
# preconditioners, on case 1 (grid, 1e6 samples in one interval, f_knee = 1 Hz),
# with the Gaussian apodization of the rows. Apodized, the band limit flattens
# the inverse spectrum below f_defl = 1/(π λ_T t_samp) (figure 11), so λ_T sets
# how strongly the low frequencies are down-weighted; without it this noise's
# rows have decayed to 1e-8 of the diagonal by lag 100 and λ_T ≥ 2^10 changes
# nothing (docs/method.md). Each solved map is written (output.maps) so that
# the report can measure its distance to the widest-band map.
# About 15 minutes on 2 cores.
name: fig7
description: case 1, apodized N^-1 with lambda_T = 2^10 ... 2^19, three preconditioners, map quality
solver: {apodize: true}
output: {maps: true}
sweep:
  solver.lambda_t: [1024, 4096, 8192, 32768, 131072, 524288]
  solver:
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
