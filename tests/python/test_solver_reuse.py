"""mapmaker.Solver keeps the operators and the coarse space from one
right-hand side to the next (the Monte-Carlo reuse)."""
import numpy as np

import mapmaker
from conftest import SCAN, SCAN_OVERRIDES, TOLERANCE


def problem(realisation):
    return mapmaker.simulate(SCAN, overrides=SCAN_OVERRIDES + [f"noise.realisation={realisation}"])


def solver(sim, **options):
    return mapmaker.Solver(sim["pixels"], sim["intervals"], nside=sim["nside"], weights=sim["weights"],
                           ninv_rows=sim["ninv_rows"], tolerance=TOLERANCE, **options)


def test_a_solver_solves_as_solve_does():
    sim = problem(0)
    once = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], nside=sim["nside"], weights=sim["weights"],
                          ninv_rows=sim["ninv_rows"], tolerance=TOLERANCE)
    s = solver(sim)
    for _ in range(2):  # and again: nothing of the first solve stays in the second
        r = s.solve(sim["tod"])
        assert np.array_equal(r.map, once.map) and np.array_equal(r.residuals, once.residuals)


def test_two_threads_in_one_solver_are_served_one_after_the_other():
    # Both returned garbage (breakdown, maps up to 1e60) before (issue 31).
    import threading
    sim = problem(0)
    s = solver(sim)
    want = s.solve(sim["tod"])
    got = [None, None]

    def work(i):
        got[i] = s.solve(sim["tod"])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in got:
        assert r.converged and r.iterations == want.iterations
        assert np.array_equal(r.map, want.map)


def test_the_first_solve_yields_the_coarse_space_of_the_next():
    first, second = problem(0), problem(1)
    s = solver(first, preconditioner="two_level", coarse_space="a_posteriori_cg", eps_tol=0.5)
    assert s.dim_z == 0
    r1 = s.solve(first["tod"])
    assert r1.preconditioner == "bd" and r1.dim_z == 0
    assert s.dim_z > 0
    r2 = s.solve(second["tod"])
    assert r2.preconditioner == "two_level" and r2.coarse_space == "a_posteriori_cg"
    assert r2.dim_z == s.dim_z and r2.ritz_values.shape == (r2.dim_z,) and np.all(r2.ritz_values < 0.5)
    assert r2.converged and r2.iterations < r1.iterations
    # Z_D is built once: the third solve reports no set-up.
    r3 = s.solve(first["tod"])
    assert r3.timings["coarse_setup_s"] == 0 and r3.dim_z == r2.dim_z
    # Same pixels, same problem: the maps agree to the tolerance.
    seen = r1.map[0] != mapmaker.UNSEEN
    assert np.allclose(r3.map[:, seen], r1.map[:, seen], rtol=0, atol=1e-5 * np.abs(r1.map[:, seen]).max())


def test_an_a_priori_space_is_built_with_the_solver():
    sim = problem(0)
    s = solver(sim, preconditioner="two_level", coarse_space="a_priori")
    assert s.dim_z == 6  # one column per interval
    r = s.solve(sim["tod"])
    assert r.dim_z == 6 and r.timings["coarse_setup_s"] > 0
    assert s.solve(problem(1)["tod"]).timings["coarse_setup_s"] == 0


def test_a_posteriori_from_a_prior_tod():
    sim = problem(0)
    noise_only = mapmaker.simulate(SCAN, overrides=SCAN_OVERRIDES + ["sky.enabled=false", "noise.realisation=7"])
    r = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], nside=sim["nside"], weights=sim["weights"],
                       ninv_rows=sim["ninv_rows"], prior_tod=noise_only["tod"], tolerance=TOLERANCE,
                       preconditioner="two_level", coarse_space="a_posteriori", eps_tol=0.5)
    assert r.converged and r.dim_z > 0 and r.timings["prior_s"] > 0


def test_progress_sees_every_iteration_and_can_stop_the_solve():
    sim = problem(0)
    s = solver(sim)
    seen = []
    r = s.solve(sim["tod"], progress=lambda i, rel: seen.append((i, rel)))
    assert [i for i, _ in seen] == list(range(1, r.iterations + 1))
    assert np.array_equal([rel for _, rel in seen], r.residuals[1:])

    class Enough(Exception):
        pass

    def stop_at_5(i, rel):
        if i == 5:
            raise Enough()

    try:
        s.solve(sim["tod"], progress=stop_at_5)
        raise AssertionError("the solve went on")
    except Enough:
        pass
    # The solver is whole after the interrupted solve.
    again = s.solve(sim["tod"])
    assert np.array_equal(again.map, r.map) and again.iterations == r.iterations
