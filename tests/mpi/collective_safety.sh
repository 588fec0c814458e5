#!/usr/bin/env bash
# Every subcommand of mapmaker is collective-safe (issue 16): under
# `mpirun -np 1, 2 and 3` each case below ends (a hang is killed by `timeout`
# and fails, 124) with the exit status it has alone, and says what it says
# once, not once per process:
#   --help, --version and the help of run, check and export;
#   check and run of a valid file, run --resume;
#   export (one process; refused with exit 2 under several);
#   a spec error, a missing experiment file, an unknown option (exit 2);
#   bad data, a NaN in an imported TOD met by one process only (exit 4 on
#     every process count: the processes agree before their first reduction,
#     so the run is recorded as failed with the same message as alone);
#   a folder locked by another writer (exit 1);
#   a write error on process 0 only, ENOSPC injected at its first write
#     (MAPMAKER_FAULT_AT, test-only; exit 1).
# usage: collective_safety.sh MPIEXEC MAPMAKER
set -euo pipefail
mpiexec=$1 mapmaker=$2
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cat >tiny.yaml <<'YAML'
name: tiny
scan: {type: big_circles, nside: 16, circles: {count: 3, revolutions: 2, samples_per_revolution: 256}}
sky: {nside: 16}
solver: {lambda_t: 32}
output: {plots: false}
sweep:
  noise.fknee_hz: [0.5, 1.0]
YAML
printf 'name: bad\nnoise: {fknee: 1}\n' >bad.yaml
failures=0
# expect NP WANT_STATUS PATTERN ARGS...: the status, and PATTERN on exactly one line of the output.
expect() {
  local np=$1 want=$2 pattern=$3
  shift 3
  local out rc n
  set +e
  out=$(timeout 60 "$mpiexec" --oversubscribe --mca pml ob1 --mca btl self,vader -np "$np" "$@" 2>&1)
  rc=$?
  set -e
  n=$(grep -c -- "$pattern" <<<"$out" || true)
  if [ "$rc" -ne "$want" ] || [ "$n" -ne 1 ]; then
    echo "FAIL: -np $np ${*:2}: exit $rc (want $want; 124: it hung), '$pattern' on $n lines (want 1)"
    sed 's/^/    /' <<<"$out" | tail -20
    failures=$((failures + 1))
  else
    echo "ok: -np $np ${*:2}: exit $rc"
  fi
}

# An export with a NaN at TOD sample 100: the f8 values start after the .npy
# header (10 bytes + its length, little-endian at bytes 8–9).
timeout 60 "$mapmaker" --log-level warn export tiny.yaml --set sweep= --out exp >/dev/null
hlen=$(od -An -tu2 -j8 -N2 exp/tod.npy | tr -d ' ')
printf '\000\000\000\000\000\000\370\177' | dd of=exp/tod.npy bs=1 seek=$((10 + hlen + 8 * 100)) conv=notrunc status=none
printf 'name: nan\ninput: {dir: exp}\noutput: {plots: false}\n' >nan.yaml

mkdir locked

for np in 1 2 3; do
  expect "$np" 0 "^usage: mapmaker \[" "$mapmaker" --help
  expect "$np" 0 "^usage: mapmaker run" "$mapmaker" run --help
  expect "$np" 0 "^usage: mapmaker check" "$mapmaker" check --help
  expect "$np" 0 "^usage: mapmaker export" "$mapmaker" export --help
  expect "$np" 0 "^mapmaker [0-9]" "$mapmaker" --version
  expect "$np" 0 ": valid, 2 runs" "$mapmaker" check tiny.yaml
  expect "$np" 0 "^table: " "$mapmaker" --log-level warn run tiny.yaml --out "run$np"
  expect "$np" 0 "resume: 2 of 2 runs taken from the journal" "$mapmaker" run tiny.yaml --out "run$np" --resume
  if [ "$np" -eq 1 ]; then
    expect 1 0 "^wrote: " "$mapmaker" --log-level warn export tiny.yaml --set sweep= --out exp1
  else
    expect "$np" 2 "export runs on one process, not under mpirun -np $np" "$mapmaker" export tiny.yaml --out "exp$np"
  fi
  expect "$np" 2 "noise.fknee: unknown key" "$mapmaker" check bad.yaml
  expect "$np" 2 "noise.fknee: unknown key" "$mapmaker" run bad.yaml --out "bad$np"
  expect "$np" 2 "missing.yaml: no such file" "$mapmaker" run missing.yaml
  expect "$np" 2 "unknown option --bogus" "$mapmaker" run tiny.yaml --bogus
  expect "$np" 4 "tod is nan at sample 100" "$mapmaker" --log-level off run nan.yaml --out "nan$np"
  # The same failure recorded alike: runs.tsv equal to the one process's.
  if [ "$np" -gt 1 ] && ! cmp -s <(cut -f1-13,15-20,21,43 nan1/runs.tsv) <(cut -f1-13,15-20,21,43 "nan$np/runs.tsv"); then
    echo "FAIL: -np $np: the failed run's record differs from one process's"
    failures=$((failures + 1))
  fi
  # Another writer's lock: this shell's own, on fd 9 (mapmaker opens the file anew, so it conflicts).
  exec 9>locked/.lock
  flock -n 9
  expect "$np" 1 "locked is in use by" "$mapmaker" run tiny.yaml --out locked
  exec 9>&-
  expect "$np" 1 "cannot write: No space left on device" -x MAPMAKER_FAULT_AT=1:enospc "$mapmaker" run tiny.yaml --out "full$np"
done
if [ "$failures" -gt 0 ]; then
  echo "$failures failed"
  exit 1
fi
echo "all cases end on 1, 2 and 3 processes"
