"""mapmaker.run runs an experiment as `mapmaker run` does: the same tables."""
import os

import yaml

import mapmaker
from conftest import SCAN, run_cli

# Everything but timings, memory and the spec hash (which differ run to run).
COMPARED = ["run", "scan", "preconditioner", "coarse_space", "dim_z", "samples", "pixels", "excluded_pixels",
            "iterations", "converged", "reason", "rel_residual", "true_rel_residual", "map_err_i_uk",
            "map_err_qu_uk", "ritz_values", "label"]


def table(path):
    rows = [l.rstrip("\n").split("\t") for l in open(path)]
    return [{k: r[rows[0].index(k)] for k in COMPARED} for r in rows[1:]]


def test_run_writes_the_cli_tables(tmp_path):
    overrides = ["sweep.solver=[{preconditioner: bd, lambda_t: 128}, "
                 "{preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.5, lambda_t: 128}]"]
    done = run_cli(["run", SCAN, "--set", overrides[0], "--out", str(tmp_path / "cli")])
    assert done.returncode == 0, done.stderr
    out = mapmaker.run(SCAN, out=str(tmp_path / "py"), overrides=overrides)
    assert out["dir"] == str(tmp_path / "py") and not out["failed"] and not out["not_converged"]
    assert table(out["runs_tsv"]) == table(tmp_path / "cli" / "runs.tsv")
    assert open(out["history_tsv"]).read() == open(tmp_path / "cli" / "history.tsv").read()
    # A dict of the same tree runs the same.
    with open(SCAN) as f:
        tree = yaml.safe_load(f)
    again = mapmaker.run(tree, out=str(tmp_path / "dict"), overrides=overrides)
    assert open(again["history_tsv"]).read() == open(out["history_tsv"]).read()
    assert os.path.exists(again["spec_yaml"])


def test_ctrl_c_stops_a_sweep_within_an_iteration(tmp_path):
    # mapmaker.run ignored Ctrl-C until the whole sweep ended (52.8 s for
    # 3 runs; the CLI stops in 0.1 s). _thread.interrupt_main() is what a
    # SIGINT does to Python: it only flags it, and the sweep must ask.
    import _thread
    import threading
    import time
    quick = os.path.join(os.path.dirname(SCAN), "..", "..", "experiments", "quickstart.yaml")
    timer = threading.Timer(1.0, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    try:
        mapmaker.run(quick, out=str(tmp_path / "q"), overrides=["sweep.seed=[1, 2, 3, 4, 5, 6, 7, 8]",
                                                                  "output.plots=false"])
    except KeyboardInterrupt:
        pass
    else:
        raise AssertionError("the sweep ran to its end")
    finally:
        timer.cancel()
    assert time.monotonic() - start < 10
    # The sweep stopped: no complete result was published.
    assert not (tmp_path / "q" / "runs.tsv").exists()
