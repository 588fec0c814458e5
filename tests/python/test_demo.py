"""experiments/demos/1_mapmaking.py prints the row `mapmaker run` writes for
the same demo: the same sizes, iterations and map errors."""
import os
import subprocess
import sys

from conftest import REPO, run_cli


def test_the_python_demo_prints_the_cli_row(tmp_path):
    yaml = os.path.join(REPO, "experiments", "demos", "1_mapmaking.yaml")
    done = run_cli(["run", yaml, "--set", "output.plots=false", "--set", "output.maps=false",
                    "--out", str(tmp_path / "cli")])
    assert done.returncode == 0, done.stderr
    rows = [l.rstrip("\n").split("\t") for l in open(tmp_path / "cli" / "runs.tsv")]
    cli = dict(zip(rows[0], rows[1]))
    demo = subprocess.run([sys.executable, os.path.join(REPO, "experiments", "demos", "1_mapmaking.py"), "--out",
                           str(tmp_path / "py")], capture_output=True, text=True, timeout=120)
    assert demo.returncode == 0, demo.stderr
    head, values = [l.split() for l in demo.stdout.splitlines()[:2]]
    py = dict(zip(head, values))
    for key in ("samples", "pixels", "excluded_pixels", "iterations", "converged"):
        assert py[key] == cli[key], key
    for key in ("map_err_i_uk", "map_err_qu_uk"):
        assert abs(float(py[key]) - float(cli[key])) <= 1e-6 * float(cli[key]), key
    for view in ("input", "map", "residual"):
        assert (tmp_path / "py" / f"demo1_{view}_i.png").stat().st_size > 1000
