# Monte-Carlo use of the a posteriori preconditioner: five noise realisations
# of case 1 (same scan, same A, five right-hand sides). The first solve uses
# M_BD and its Lanczos coefficients give Z_D (eps_tol 0.3); the other four use
# the two-level preconditioner. runs.tsv shows the iterations of each solve and
# the set-up amortised over the series. About 25 s on 2 cores.
name: twolevel_monte_carlo
description: case 1, five noise realisations, Z_D from the first (BD) solve
noise: {fknee_hz: 1.0, realisations: 5}
solver: {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3}
