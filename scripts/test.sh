#!/usr/bin/env bash
# Set up, build, and run the whole default test suite (ctest; the heavy
# `study` label and issue 28's two-level `battery`, about 12 minutes on 2
# cores, are excluded: `ctest -L battery` in build/ runs it, and CI does).
# Ends with ctest's summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# Open MPI refuses root unless told; the MPI tests launch mpirun themselves.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd build
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" -LE 'study|battery'
