"""The module solves what the CLI solves, bit for bit: solve_export on an
export directory, solve on its arrays, and solve on simulate()'s arrays, for
M_BD and the two-level preconditioners the import offers (a posteriori:
test_a_posteriori.py)."""
import numpy as np
import pytest

import mapmaker
from conftest import SCAN, SCAN_OVERRIDES, TOLERANCE, cli_solve, history_text

SOLVERS = {
    "bd": {"preconditioner": "bd"},
    "a_priori": {"preconditioner": "two_level", "coarse_space": "a_priori"},
    "a_priori_adef1_float64_zero_start": {"preconditioner": "two_level", "coarse_space": "a_priori",
                                          "variant": "adef1", "coarse_storage": "float64", "start": "zero"},
    "restart": {"preconditioner": "two_level", "coarse_space": "a_posteriori_restart", "harvest_iterations": 20,
                "eps_tol": 0.5},
}


@pytest.fixture(scope="module", params=sorted(SOLVERS))
def case(request, export_dir, work):
    name = request.param
    solver = dict(SOLVERS[name], tolerance=TOLERANCE)
    return name, solver, cli_solve(export_dir, str(work / ("cli_" + name)), solver)


def assert_same_as_cli(result, cli):
    iterations, history, cli_map = cli
    assert result.iterations == iterations
    assert history_text(result.residuals) == history
    cli_map = cli_map if result.stokes == "IQU" else cli_map.reshape(-1)
    assert result.map.shape == cli_map.shape
    assert np.array_equal(result.map, cli_map), "the maps differ"


def test_solve_export_equals_the_cli_bit_for_bit(case, export_dir):
    name, solver, cli = case
    result = mapmaker.solve_export(export_dir, **solver)
    assert result.converged and result.reason == "converged"
    assert_same_as_cli(result, cli)
    if name != "bd":
        assert result.dim_z > 0 and result.preconditioner == "two_level"


def test_solve_on_the_arrays_equals_the_cli_bit_for_bit(case, arrays):
    _, solver, cli = case
    a = arrays
    result = mapmaker.solve(a["pixels"], a["tod"], a["intervals"], nside=a["nside"], weights=a["weights"],
                            ninv_rows=a["ninv_rows"], **solver)
    assert_same_as_cli(result, cli)


def test_simulate_returns_the_exported_arrays(arrays):
    sim = mapmaker.simulate(SCAN, overrides=SCAN_OVERRIDES)
    for name in ["pixels", "weights", "tod", "intervals", "ninv_rows"]:
        assert sim[name].dtype == arrays[name].dtype, name
        assert np.array_equal(sim[name], arrays[name]), name
    assert sim["nside"] == arrays["nside"] and sim["stokes"] == "IQU" and sim["lambda_t"] == 128


def test_a_dict_spec_simulates_as_its_yaml_file():
    import yaml
    with open(SCAN) as f:
        tree = yaml.safe_load(f)
    from_dict = mapmaker.simulate(tree, overrides=SCAN_OVERRIDES)
    from_file = mapmaker.simulate(SCAN, overrides=SCAN_OVERRIDES)
    assert np.array_equal(from_dict["tod"], from_file["tod"])


def test_psd_parameters_give_the_rows_the_simulation_used(arrays):
    sim = mapmaker.simulate(SCAN, overrides=SCAN_OVERRIDES)
    by_rows = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], nside=sim["nside"], weights=sim["weights"],
                             ninv_rows=sim["ninv_rows"], tolerance=TOLERANCE)
    by_psd = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], nside=sim["nside"], psi=sim["psi"],
                            noise=sim["noise"], lambda_t=sim["lambda_t"], tolerance=TOLERANCE)
    assert np.array_equal(by_rows.map, by_psd.map)
    assert np.array_equal(by_rows.residuals, by_psd.residuals)


def test_int32_pixels_and_a_non_contiguous_tod_solve_the_same(arrays):
    a = arrays
    reference = mapmaker.solve(a["pixels"], a["tod"], a["intervals"], nside=a["nside"], weights=a["weights"],
                               ninv_rows=a["ninv_rows"], tolerance=TOLERANCE)
    strided = np.repeat(a["tod"], 2)[::2]
    assert not strided.flags["C_CONTIGUOUS"] or strided.base is not None
    other = mapmaker.solve(a["pixels"].astype(np.int32), strided, a["intervals"].astype(np.int32),
                           nside=a["nside"], weights=a["weights"], ninv_rows=a["ninv_rows"], tolerance=TOLERANCE)
    assert np.array_equal(reference.map, other.map)


def test_the_result_describes_the_solve(arrays):
    a = arrays
    r = mapmaker.solve(a["pixels"], a["tod"], a["intervals"], nside=a["nside"], weights=a["weights"],
                       ninv_rows=a["ninv_rows"], tolerance=TOLERANCE)
    npix = 12 * a["nside"] ** 2
    assert r.map.shape == (3, npix) and r.hits.shape == (npix,) and r.hits.dtype == np.int64
    assert r.hits.sum() == a["pixels"].size
    assert np.array_equal(r.hits, np.bincount(a["pixels"], minlength=npix))
    solved = r.map[0] != mapmaker.UNSEEN
    assert solved.sum() == r.solved_pixels == r.observed_pixels - r.excluded_pixels
    assert np.all(r.hits[solved] > 0)
    assert r.residuals.shape == (r.iterations + 1,) and r.residuals[0] == 1.0 and r.residuals[-1] < TOLERANCE
    assert r.samples == a["pixels"].size and r.intervals == a["intervals"].shape[0]
    assert r.timings["solve_s"] > 0 and r.dim_z == 0 and r.ritz_values.size == 0


def test_intensity_only_without_weights(arrays):
    a = arrays
    r = mapmaker.solve(a["pixels"], a["tod"], a["intervals"], nside=a["nside"], ninv_rows=a["ninv_rows"],
                       tolerance=TOLERANCE)
    assert r.stokes == "I" and r.map.shape == (12 * a["nside"] ** 2,) and r.converged
