"""Under mpirun, solve(..., comm=MPI.COMM_WORLD) with each process passing
its own intervals, and solve_export(..., comm=...), give the CLI's results on
the same number of processes, bit for bit, for 1, 2 and 3 processes."""
import os
import subprocess
import sys

import numpy as np
import pytest

import mapmaker

from conftest import TOLERANCE, cli_solve, history_text, mpiexec

pytest.importorskip("mpi4py")
HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.mark.parametrize("processes", [1, 2, 3])
def test_processes_give_the_cli_results(processes, export_dir, work, arrays):
    out = work / f"mpi{processes}"
    out.mkdir()
    cmd = [mpiexec(), "--oversubscribe", "--mca", "pml", "ob1", "--mca", "btl", "self,vader", "-np",
           str(processes), sys.executable, os.path.join(HERE, "mpi_solve.py"), export_dir, str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=HERE)
    assert done.returncode == 0, done.stdout + done.stderr
    hits = np.bincount(arrays["pixels"], minlength=12 * arrays["nside"] ** 2)
    for name, solver in (("bd", {"preconditioner": "bd"}),
                         ("a_priori", {"preconditioner": "two_level", "coarse_space": "a_priori"})):
        iterations, history, cli_map = cli_solve(export_dir, str(out / ("cli_" + name)),
                                                 dict(solver, tolerance=TOLERANCE), np_=processes)
        for how in ("arrays", "export"):
            r = np.load(out / f"{name}_{how}.npz")
            assert int(r["iterations"]) == iterations, (name, how)
            assert history_text(r["residuals"]) == history, (name, how)
            assert np.array_equal(r["map"], cli_map), (name, how, "the maps differ")
            assert np.array_equal(r["hits"], hits), (name, how)
    # A NaN in the last process's share stops every process with an exception.
    messages = [(out / f"error{r}.txt").read_text() for r in range(processes)]
    first, last = mapmaker.interval_share(arrays["intervals"], processes, processes - 1)
    t0, t1 = arrays["intervals"][first, 0], arrays["intervals"][last - 1, 1]
    assert messages[-1].startswith(f"arrays: tod is nan at sample {t0 + (t1 - t0) // 2} (interval ")
    for m in messages[:-1]:
        assert m == f"process {processes - 1} of {processes} failed its checks (its own exception says why): " \
                    "nothing was solved"
