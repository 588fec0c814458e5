"""The a posteriori coarse spaces from Python equal the CLI's: `mapmaker run`
extracts them from a noise-only previous system, realisation 2⁴⁰ + r of the
run's noise (experiments/run/run_data.hpp, kPriorRealisation); simulate() gives
that TOD with the sky off, and solve(prior_tod=...) then solves as the CLI."""
import os

import pytest

import mapmaker
from conftest import SCAN, TOLERANCE, history_text, run_cli

PRIOR_REALISATION = 2**40


@pytest.mark.parametrize("space", ["a_posteriori", "a_posteriori_cg"])
def test_a_posteriori_from_python_equals_the_cli(space, tmp_path):
    solver = {"preconditioner": "two_level", "coarse_space": space, "eps_tol": 0.5, "lambda_t": 128,
              "tolerance": TOLERANCE}
    point = "{" + ", ".join(f"{k}: {v}" for k, v in solver.items()) + "}"
    done = run_cli(["run", SCAN, "--set", f"sweep.solver=[{point}]", "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    rows = [l.rstrip("\n").split("\t") for l in open(tmp_path / "runs.tsv")]
    cli = dict(zip(rows[0], rows[1]))
    history = [l.split("\t")[2].strip() for l in open(tmp_path / "history.tsv").readlines()[1:]]
    drift = [l.split("\t")[3].strip() for l in open(tmp_path / "history.tsv").readlines()[1:]]

    overrides = ["sweep=", "solver.lambda_t=128"]
    sim = mapmaker.simulate(SCAN, overrides=overrides)
    prior = mapmaker.simulate(SCAN, overrides=overrides + ["sky.enabled=false",
                                                           f"noise.realisation={PRIOR_REALISATION}"])
    r = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], nside=sim["nside"], psi=sim["psi"],
                       ninv_rows=sim["ninv_rows"], prior_tod=prior["tod"], **solver)
    assert r.dim_z == int(cli["dim_z"]) > 0
    assert ",".join("%.10g" % v for v in r.ritz_values[:8]) + ("" if r.dim_z <= 8 else ",...") == cli["ritz_values"]
    assert r.iterations == int(cli["iterations"])
    assert history_text(r.residuals) == history
    # A-DEF2's deflation guard: the same drift history and restorations, held within 1e-8.
    assert history_text(r.coarse_drift) == drift
    assert r.restorations == int(cli["restorations"])
    assert len(r.coarse_drift) == r.iterations + 1 and max(r.coarse_drift) <= 1e-8
