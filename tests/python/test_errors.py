"""Bad data and bad options raise Python exceptions, never a crash, with the
messages of the CLI's checks (experiments/run/validate_problem.hpp): the same text
for an export, the same text naming "arrays" for arrays."""
import os
import re

import numpy as np
import pytest

import mapmaker
from conftest import SCAN, cli_solve, load_export, run_cli


def cli_error(export_dir, work_dir):
    """The message the CLI records for a run of this export that fails its checks."""
    with pytest.raises(AssertionError):
        cli_solve(export_dir, work_dir, {"preconditioner": "bd"})
    runs = [l.rstrip("\n").split("\t") for l in open(os.path.join(work_dir, "runs.tsv"))]
    row = dict(zip(runs[0], runs[1]))
    assert row["reason"] == "error"
    return row["detail"]


def solve_arrays(a, **changes):
    args = dict(nside=a["nside"], weights=a["weights"], ninv_rows=a["ninv_rows"])
    pixels, tod, intervals = changes.pop("pixels", a["pixels"]), changes.pop("tod", a["tod"]), \
        changes.pop("intervals", a["intervals"])
    args.update(changes)
    return mapmaker.solve(pixels, tod, intervals, **args)


def damage(d, name, change):
    x = np.load(os.path.join(d, name + ".npy"))
    change(x)
    np.save(os.path.join(d, name + ".npy"), x)


CASES = {
    "nan_tod": ("tod", lambda x: x.__setitem__(5000, np.nan), "tod is nan at sample 5000"),
    "pixel_outside": ("pixels", lambda x: x.__setitem__(7, 99999), "has pixel 99999, outside the map"),
    "i_weight": ("weights", lambda x: x.__setitem__((3, 0), 0.5), "pointing weight I is 0.5"),
    "qu_weight": ("weights", lambda x: x.__setitem__((9, 1), 2.0), "Q² + U²"),
    "intervals": ("intervals", lambda x: x.__setitem__((2, 0), x[2, 0] + 1), "must tile"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_data_give_the_cli_message(case, bad_export, tmp_path):
    name, change, expected = CASES[case]
    damage(bad_export, name, change)
    message = cli_error(bad_export, str(tmp_path / "cli"))
    assert expected in message
    with pytest.raises(mapmaker.DataError) as e:
        mapmaker.solve_export(bad_export)
    assert str(e.value) == message
    assert isinstance(e.value, ValueError)
    with pytest.raises(mapmaker.DataError) as e:
        solve_arrays(load_export(bad_export))
    assert str(e.value) == message.replace("input " + bad_export, "arrays")


def test_wrong_dtypes_raise_type_errors(arrays):
    with pytest.raises(TypeError, match=r"pixels: expected dtype int64 or int32, got float64"):
        solve_arrays(arrays, pixels=arrays["pixels"].astype(np.float64))
    with pytest.raises(TypeError, match=r"tod: expected dtype float64, got float32"):
        solve_arrays(arrays, tod=arrays["tod"].astype(np.float32))
    with pytest.raises(TypeError, match=r"weights: expected dtype float64, got >f8"):
        solve_arrays(arrays, weights=arrays["weights"].astype(">f8"))
    with pytest.raises(TypeError, match=r"tod: expected an array, got None"):
        solve_arrays(arrays, tod=None)


def test_wrong_shapes_raise_value_errors(arrays):
    n = arrays["pixels"].size
    with pytest.raises(ValueError, match=re.escape(f"tod has shape [{n - 1}]: expected [{n}]")):
        solve_arrays(arrays, tod=arrays["tod"][:-1])
    with pytest.raises(ValueError, match=re.escape(f"weights has shape [{n}, 2]: expected [{n}, 3]")):
        solve_arrays(arrays, weights=arrays["weights"][:, :2])
    with pytest.raises(ValueError, match=re.escape("ninv_rows has shape [5, 129]: expected [6, 129]")):
        solve_arrays(arrays, ninv_rows=arrays["ninv_rows"][:5])
    with pytest.raises(ValueError, match=r"expected \[n_intervals, 2\]"):
        solve_arrays(arrays, intervals=arrays["intervals"].reshape(-1))
    with pytest.raises(ValueError, match=r"nside = 33: must be a power of two"):
        solve_arrays(arrays, nside=33)
    # A float or missing nside: named, not pybind11's "incompatible function arguments" with the arrays dumped.
    with pytest.raises(TypeError, match=r"^solve\(\): nside: expected an integer, got 32.0 \(float\)$"):
        solve_arrays(arrays, nside=32.0)
    with pytest.raises(TypeError, match=r"^Solver\(\): nside is missing"):
        mapmaker.Solver(arrays["pixels"], arrays["intervals"], weights=arrays["weights"],
                        ninv_rows=arrays["ninv_rows"])
    with pytest.raises(ValueError, match=r"psi and weights both given"):
        solve_arrays(arrays, psi=np.zeros(n))
    with pytest.raises(ValueError, match=r"lambda_t = 64, but ninv_rows has 129 columns"):
        solve_arrays(arrays, lambda_t=64)


def test_bad_options_give_the_yaml_message(arrays, export_dir, tmp_path):
    with pytest.raises(mapmaker.SpecError) as e:
        solve_arrays(arrays, preconditioner="bj2")
    spec = tmp_path / "bad.yaml"
    spec.write_text("name: bad\ninput: {dir: %s}\nsolver: {preconditioner: bj2}\n" % export_dir)
    done = run_cli(["check", str(spec)])
    assert done.returncode == 2
    cli_message = done.stderr.strip().split(": ", 2)[2]  # after "mapmaker: FILE: "
    assert str(e.value) == "solve(): " + cli_message
    with pytest.raises(mapmaker.SpecError, match=r"solver.tolerence: unknown key"):
        solve_arrays(arrays, tolerence=1e-6)
    with pytest.raises(mapmaker.SpecError, match=r"solver.coarse_space.*needs a simulated noise-only previous system"):
        mapmaker.solve_export(export_dir, preconditioner="two_level", coarse_space="a_posteriori")
    with pytest.raises(ValueError, match=r"needs prior_tod"):
        solve_arrays(arrays, preconditioner="two_level", coarse_space="a_posteriori_cg")
    with pytest.raises(mapmaker.SpecError, match=r"no such file"):
        mapmaker.simulate("no/such.yaml")
    with pytest.raises(TypeError, match=r"comm: expected an mpi4py communicator"):
        solve_arrays(arrays, comm=3)


def test_a_spec_that_contains_itself_raises_a_value_error_not_a_crash():
    """A dict or list inside itself recursed until the interpreter died (issue 31)."""
    spec = {"name": "x", "scan": {"type": "grid", "nside": 32}}
    spec["scan"]["self"] = spec
    with pytest.raises(ValueError, match=r"scan\.self: a dict or list that contains itself"):
        mapmaker.simulate(spec)
    loop = [1.0]
    loop.append(loop)
    with pytest.raises(ValueError, match=r"noise\.fknee_hz\[1\]: a dict or list that contains itself"):
        mapmaker.simulate({"name": "x", "noise": {"fknee_hz": loop}})
    # One dict used twice, not inside itself, is no cycle.
    shared = {"lambda_t": 128}
    out = mapmaker.simulate({"name": "x", "scan": {"nside": 32, "grid": {"lines": 8, "passes": 2}},
                             "sky": {"nside": 32}, "solver": shared, "sweep": {"solver": [shared, dict(shared)]}})
    assert out["nside"] == 32


def test_solve_warns_as_run_does_when_many_pixels_are_excluded():
    # solve() excluded pixels without a word; run() warns above 0.5 % (issue 30).
    # The tiny scan's edge pixels are seen at too few angles: 8 % excluded.
    sim = mapmaker.simulate(SCAN)
    args = dict(nside=sim["nside"], psi=sim["psi"], ninv_rows=sim["ninv_rows"])
    with pytest.warns(UserWarning, match=r"excluded (\d+) of (\d+) observed pixels \(.* %, rcond < 0.001\)") as w:
        r = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], **args)
    assert f"excluded {r.excluded_pixels} of" in str(w[0].message)
    with pytest.warns(UserWarning, match=r"excluded"):
        mapmaker.Solver(sim["pixels"], sim["intervals"], **args)
