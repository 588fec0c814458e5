# The paper's figure 1: the 20 smallest and 20 largest eigenvalues and the
# condition number of A, M_BD A, M_2lvl,S A and M_2lvl,D A for a polarised
# example (case 1 at nside 128: 64 lines x 4 passes x 1000 samples), from 300
# Arnoldi steps on M A per run (output.spectrum_steps). Writes spectrum.tsv
# and spectrum.png beside the usual tables. About 10 s on 2 cores.
name: fig1
description: extreme eigenvalues, case 1 scaled (nside 128), IQU
scan: {nside: 128, grid: {lines: 64, passes: 4}}
sky: {nside: 128}
solver: {lambda_t: 1024}
output: {spectrum_steps: 300}
sweep:
  solver:
    - {preconditioner: none, max_iterations: 3000}
    - {preconditioner: bd}
    - {preconditioner: two_level, coarse_space: a_priori}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.3}
