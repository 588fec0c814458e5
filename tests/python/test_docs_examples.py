"""docs/python.md's examples run as written: each ```python block in a fresh
folder where experiments/ and tests/ are the repository's, the MPI one under
mpirun on 2 processes."""
import os
import re
import subprocess
import sys

import pytest

from conftest import REPO, mpiexec


def all_blocks():
    with open(os.path.join(REPO, "docs", "python.md")) as f:
        return re.findall(r"```python\n(.*?)```", f.read(), re.S)


def blocks():
    return [b for b in all_blocks() if "mpi4py" not in b]


def fresh_folder(tmp_path):
    for name in ("experiments", "tests"):
        os.symlink(os.path.join(REPO, name), tmp_path / name)


@pytest.mark.parametrize("index", range(len(blocks())))
def test_the_example_runs_as_written(index, tmp_path):
    code = blocks()[index]
    fresh_folder(tmp_path)
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    if index == 0:
        for f in ("demo1_map.fits", "demo1_i.png", "demo1_hits.png"):
            assert (tmp_path / f).stat().st_size > 1000, f
        assert "converged" in done.stdout
    elif "detectors" in code:  # "Several detectors": each interval's detector, its σ², a converged solve
        first, second = done.stdout.splitlines()[:2]
        assert first.startswith("[0 0 0 0 1 1 1 1] [8.8e-10"), done.stdout
        assert second.startswith("True "), done.stdout
    else:
        lines = [l.split() for l in done.stdout.splitlines() if l[:1].isdigit()]
        assert [l[1] for l in lines] == ["bd", "two_level", "two_level"], done.stdout
        assert int(lines[1][-2]) < int(lines[0][-2]), done.stdout


def test_the_mpi_example_runs_as_written(tmp_path):
    pytest.importorskip("mpi4py")
    (code,) = [b for b in all_blocks() if "mpi4py" in b]
    fresh_folder(tmp_path)
    (tmp_path / "example.py").write_text(code)
    done = subprocess.run([mpiexec(), "--oversubscribe", "--mca", "pml", "ob1", "--mca", "btl", "self,vader", "-np",
                           "2", sys.executable, "example.py"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "intervals per process [3, 3] of 6" in done.stdout, done.stdout
    assert "<mapmaker.Result IQU nside 32, bd: converged" in done.stdout
