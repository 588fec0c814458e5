"""Fixtures of the Python module's tests: a small exported problem (the MPI
test's six-interval big-circle scan, nside 32) and the CLI's solves of it, to
compare with, bit for bit. run_pytest.sh sets MAPMAKER_CLI and PYTHONPATH."""
import os
import shutil
import subprocess

import numpy as np
import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCAN = os.path.join(REPO, "tests", "mpi", "tiny_circles.yaml")
# The experiment's first sweep point, with a narrow band: a solve takes ~10 ms.
SCAN_OVERRIDES = ["sweep=", "solver.lambda_t=128"]
TOLERANCE = 1e-8


def cli():
    path = os.environ.get("MAPMAKER_CLI")
    if not path:
        pytest.skip("MAPMAKER_CLI not set (run through ctest: tests/python/run_pytest.sh)")
    return path


def mpiexec():
    return os.environ.get("MAPMAKER_MPIEXEC", "mpiexec")


def run_cli(args, np_=1, timeout=120):
    """`mapmaker ARGS` on np_ processes; returns the completed process."""
    cmd = [cli(), "--log-level", "warn"] + args
    if np_ > 1:
        cmd = [mpiexec(), "--oversubscribe", "--mca", "pml", "ob1", "--mca", "btl", "self,vader", "-np",
               str(np_)] + cmd
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def cli_solve(export_dir, out_dir, solver, np_=1):
    """The CLI's solve of an export: (iterations, history strings, map (n_stokes, npix))."""
    import healpy as hp
    os.makedirs(out_dir, exist_ok=True)
    spec = os.path.join(out_dir, "import.yaml")
    with open(spec, "w") as f:
        f.write("name: py_import\ninput: {dir: %s}\noutput: {plots: false, maps: true}\nsolver: {%s}\n"
                % (export_dir, ", ".join(f"{k}: {v}" for k, v in solver.items())))
    done = run_cli(["run", spec, "--out", out_dir], np_=np_)
    assert done.returncode == 0, done.stderr
    rows = [l.rstrip("\n").split("\t") for l in open(os.path.join(out_dir, "runs.tsv"))]
    head = rows[0]
    iterations = int(rows[1][head.index("iterations")])
    history = [l.split("\t")[2].strip() for l in open(os.path.join(out_dir, "history.tsv")).readlines()[1:]]
    m = hp.read_map(os.path.join(out_dir, "run1_map.fits"), field=None, dtype=None)
    return iterations, history, np.asarray(m)


def history_text(residuals):
    """history.tsv's spelling of the residuals (fmt_double: %.10g)."""
    return ["%.10g" % r for r in residuals]


def load_export(d):
    names = ["pixels", "weights", "tod", "intervals", "ninv_rows"]
    a = {n: np.load(os.path.join(d, n + ".npy")) for n in names}
    import yaml
    with open(os.path.join(d, "manifest.yaml")) as f:
        a["nside"] = yaml.safe_load(f)["nside"]
    return a


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("mapmaker_py")


@pytest.fixture(scope="session")
def export_dir(work):
    d = str(work / "export")
    done = run_cli(["export", SCAN] + sum((["--set", o] for o in SCAN_OVERRIDES), []) + ["--out", d])
    assert done.returncode == 0, done.stderr
    return d


@pytest.fixture(scope="session")
def arrays(export_dir):
    return load_export(export_dir)


@pytest.fixture()
def bad_export(export_dir, tmp_path):
    """A copy of the export, to be damaged by the test."""
    d = str(tmp_path / "bad")
    shutil.copytree(export_dir, d)
    return d
