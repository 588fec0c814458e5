# How much of the a posteriori gain a small coarse space keeps (the question of
# the paper's figure 6): case 1, Z_D from the first (BD) solve's Lanczos
# coefficients capped at rank 8, 32 and 64, each used on a second realisation.
# About 25 s on 2 cores.
name: twolevel_rank
description: case 1, a posteriori (CG) coarse space capped at rank 8, 32, 64
noise: {realisations: 2}
solver: {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3}
sweep:
  solver.rank: [8, 32, 64]
