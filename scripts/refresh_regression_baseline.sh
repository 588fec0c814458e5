#!/usr/bin/env bash
# Rewrites tests/regression/baseline.tsv from the current build: the iteration
# counts, converged flags and coarse-space dimensions the `regression` tests
# compare against. Run it only when a change of those counts is intended (a
# new algorithm, a new experiment file), and commit the new baseline with the
# change that explains it (docs/regression.md).
# usage: scripts/refresh_regression_baseline.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -x "$build/bin/mapmaker" ] || { echo "no $build/bin/mapmaker: build first (cmake --build $build)" >&2; exit 1; }
bash tests/regression/regression.sh refresh "$build/bin/mapmaker" tests/regression/baseline.tsv tests/regression/*.yaml
git --no-pager diff --stat -- tests/regression/baseline.tsv || true
