"""docs/python.md's examples run as written (the MPI one runs in test_mpi.py's
form, mpi_solve.py): each ```python block but that one, in a fresh folder
where experiments/ is the repository's."""
import os
import re
import subprocess
import sys

import pytest

from conftest import REPO


def blocks():
    with open(os.path.join(REPO, "docs", "python.md")) as f:
        text = f.read()
    return [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "mpi4py" not in b]


@pytest.mark.parametrize("index", range(len(blocks())))
def test_the_example_runs_as_written(index, tmp_path):
    code = blocks()[index]
    os.symlink(os.path.join(REPO, "experiments"), tmp_path / "experiments")
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    if index == 0:
        for f in ("demo1_map.fits", "demo1_i.png", "demo1_hits.png"):
            assert (tmp_path / f).stat().st_size > 1000, f
        assert "converged" in done.stdout
    else:
        lines = [l.split() for l in done.stdout.splitlines() if l[:1].isdigit()]
        assert [l[1] for l in lines] == ["bd", "two_level", "two_level"], done.stdout
        assert int(lines[1][-2]) < int(lines[0][-2]), done.stdout
