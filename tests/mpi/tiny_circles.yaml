# A small big-circle problem (6 stationary intervals) for the MPI equivalence
# test: BD, the a priori and the three a posteriori two-level preconditioners
# (from Arnoldi, from a prior PCG, harvested in the solve), solved to 1e-8.
name: mpi_tiny
scan: {type: big_circles, nside: 32, circles: {count: 6, revolutions: 2, samples_per_revolution: 1024}}
sky: {nside: 32}
noise: {fknee_hz: [0.5, 1.0]}
output: {plots: false}
sweep:
  solver:
    - {preconditioner: bd, lambda_t: 128, tolerance: 1.0e-8}
    - {preconditioner: two_level, coarse_space: a_priori, lambda_t: 128, tolerance: 1.0e-8}
    - {preconditioner: two_level, coarse_space: a_posteriori, eps_tol: 0.5, lambda_t: 128, tolerance: 1.0e-8}
    - {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.5, lambda_t: 128, tolerance: 1.0e-8}
    - {preconditioner: two_level, coarse_space: a_posteriori_restart, harvest_iterations: 20, eps_tol: 0.5, lambda_t: 128, tolerance: 1.0e-8}
