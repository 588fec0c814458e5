#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (MAPMAKER_SANITIZE=ON, -fno-sanitize-recover=undefined: any UB fails its
# test), built in build-asan/ and run with ctest minus the `study` and `bench`
# labels, and minus `battery` (issue 28's numerical battery: iteration counts,
# not memory, and 5 minutes uninstrumented). Needs the packages of scripts/setup.sh; .ci/run calls it after
# scripts/test.sh. Ends with ctest's summary.
#
# -O1 -g1: ASan's recommended optimisation, with line tables for the reports,
# and the quickest build of the instrumented code on CI's two cores.
#
# Leaks: LeakSanitizer is on for the unit tests, which never start MPI. It is
# off (detect_leaks=0) for the `cli`, `mpi`, `regression` and `hostile` labels, whose mapmaker binary
# runs MPI_Init: Open MPI keeps buffers until exit and dlcloses its MCA
# components in MPI_Finalize, so LeakSanitizer reports ~15 leaks per run with
# stacks that end in "<unknown module>", which no suppression by library can
# match. Addresses and undefined behaviour are still checked there.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DMAPMAKER_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" >/dev/null
cmake --build build-asan -j"$jobs"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
asan="halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cd build-asan
status=0
ASAN_OPTIONS="$asan:detect_leaks=1" ctest --output-on-failure -j"$jobs" -LE 'study|bench|cli|mpi|regression|battery|hostile' || status=1
# The hostile corpus's 10 s a case is for the optimised build: 40 s here; its
# one case that only Open MPI's start meets is skipped (MAPMAKER_SANITIZED).
MAPMAKER_HOSTILE_LIMIT_S=40 MAPMAKER_SANITIZED=1 ASAN_OPTIONS="$asan:detect_leaks=0" \
  ctest --output-on-failure -j"$jobs" -L 'cli|mpi|regression|hostile' || status=1
exit $status
