#!/usr/bin/env bash
# The ctest PythonModuleMatchesTheCli: the pytest suite of tests/python on the
# module of this build, against this build's CLI. Skipped (exit 77) when the
# interpreter lacks pytest, numpy or healpy (Debian: python3-pytest,
# python3-numpy, python3-healpy; mpi4py for the MPI cases).
# usage: run_pytest.sh PYTHON MODULE_DIR MAPMAKER [MPIEXEC]
set -euo pipefail
py=$1 module_dir=$2
export MAPMAKER_CLI=$3 MAPMAKER_MPIEXEC=${4:-mpiexec}
"$py" -c 'import pytest, numpy, healpy' 2>/dev/null || { echo "skipped: $py lacks pytest, numpy or healpy"; exit 77; }
here=$(cd "$(dirname "$0")" && pwd)
export PYTHONPATH=$module_dir${PYTHONPATH:+:$PYTHONPATH}
# One thread per process, for the CLI as for the module: the threads' partial
# sums would move the last bits, and the comparisons are bit for bit.
export OMP_NUM_THREADS=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export MPLBACKEND=Agg
export PYTHONDONTWRITEBYTECODE=1  # no __pycache__ in the source tree
cd "$here"
exec timeout 280 "$py" -m pytest -q -p no:cacheprovider "$here"
