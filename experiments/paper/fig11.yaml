# The paper's figure 11 (appendix D): what the band limit λ_T and the Gaussian
# apodization do to the first row of N⁻¹ and to the inverse noise spectrum that
# row implies, for λ_T = 10^4, 2000, 500 and 100 (the paper's values), without
# and with apodization, f_knee = 1 Hz at 50 Hz. noise_filter.tsv compares the
# frequency below which the implied spectrum has flattened (f_flat, where it
# falls below half the exact one) with the paper's f_defl = 1/(π λ_T t_samp).
# Nothing is solved; about 2 s.
name: fig11
description: band limit and apodization of N^-1, rows and implied inverse spectra
mode: noise_filter
noise: {fknee_hz: 1.0}
sweep:
  solver.apodize: [false, true]
  solver.lambda_t: [10000, 2000, 500, 100]
