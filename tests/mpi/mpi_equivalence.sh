#!/usr/bin/env bash
# MPI tests of issue 5, through the real binary under mpirun:
#  1. the iteration counts and every residual of the history are the same for
#     1, 2 and 3 processes (3 oversubscribed), within 1e-9 relative, for BD and
#     the two-level preconditioners (6 intervals shared out);
#  2. flagged samples change nothing in that either;
#  2a. nor do several detectors (scan.detectors), nor mpi.groups (the runs
#      shared out over process groups, and a Monte-Carlo series' realisations);
#  2b. more processes than intervals (a one-interval scan on 3 processes: two hold
#     no data and still take part in every reduction) changes nothing;
#  3. an export of the 6-interval problem, imported on 1 and 3 processes (each
#     reading only its intervals' samples), gives the simulated solve's
#     iterations and residuals (BD and a priori: the imports refuse a posteriori);
#  4. a spec error stops every process with one message and exit status 2;
#  5. `check` of a valid file ends on 1, 2 and 3 processes (its memory guard is
#     collective), printing its table once.
# usage: mpi_equivalence.sh MPIEXEC MAPMAKER SOURCE_DIR
set -euo pipefail
# One thread per process in every run, serial included: the comparison is of
# process counts, and the threads' partial sums would move the last bits too.
export OMP_NUM_THREADS=1
mpiexec=$1 mapmaker=$2 src=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # run NP OUT ARGS...
  local np=$1 out=$2
  shift 2
  timeout 300 "$mpiexec" --oversubscribe --mca pml ob1 --mca btl self,vader -np "$np" \
    "$mapmaker" --log-level warn run "$@" --out "$work/$out" >/dev/null
}
# Same runs and iterations, residuals within 1e-9 relative (column 3 of
# history.tsv's four: run, iter, rel_residual, coarse_drift).
# The process count changes the order in which a shared pixel's partial sums
# are added, and CG carries that round-off on; history.tsv prints 10 digits, so
# 1e-10 would be its print resolution (seen: 1.4e-10 after 54 iterations).
same() {  # same OUT_A OUT_B
  local a=$work/$1 b=$work/$2
  cmp -s <(cut -f1,5,6,8,19,20 "$a/runs.tsv") <(cut -f1,5,6,8,19,20 "$b/runs.tsv") ||
    { echo "FAIL: $1 and $2 differ in runs or iterations"; diff <(cut -f1,5,6,8,19,20 "$a/runs.tsv") <(cut -f1,5,6,8,19,20 "$b/runs.tsv"); exit 1; }
  paste "$a/history.tsv" "$b/history.tsv" | awk -F'\t' -v name="$1 vs $2" '
    NR > 1 {
      if ($1 != $5 || $2 != $6) { print "FAIL: " name ": history rows differ at line " NR; exit 1 }
      d = $3 - $7; if (d < 0) d = -d; r = d / ($3 > 0 ? $3 : 1); if (r > m) m = r
    }
    END { if (m > 1e-9) { printf "FAIL: %s: residuals differ by %.3e relative\n", name, m; exit 1 }
          printf "ok: %s, %d residuals, largest relative difference %.3e\n", name, NR - 1, m }'
}
# Rows with the ranks column as given.
ranks_are() { awk -F'\t' -v want="$2" 'NR > 1 && $13 != want { bad = 1 } END { exit bad }' "$work/$1/runs.tsv"; }
# A run on NP processes whose log (stderr) is printed, stdout dropped.
logged_run() {  # logged_run NP OUT ARGS...
  local np=$1 out=$2
  shift 2
  timeout 300 "$mpiexec" --oversubscribe --mca pml ob1 --mca btl self,vader -np "$np" "$mapmaker" run "$@" \
    --out "$work/$out" 2>&1 >/dev/null
}
# Maps run1 … runN of two results: the same pixels seen, values within 1e-9
# relative (healpy).
maps_agree() {  # maps_agree OUT_A OUT_B N
  /usr/bin/python3 - "$work/$1" "$work/$2" "$3" <<'PY'
import sys, healpy as hp, numpy as np
a, b, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
worst = 0
for k in range(1, n + 1):
    x = hp.read_map(f"{a}/run{k}_map.fits", field=None, dtype=None)
    y = hp.read_map(f"{b}/run{k}_map.fits", field=None, dtype=None)
    seen = x[0] != hp.UNSEEN
    assert np.array_equal(seen, y[0] != hp.UNSEEN), k
    worst = max(worst, np.max(np.abs(x[:, seen] - y[:, seen])) / np.max(np.abs(x[:, seen])))
assert worst < 1e-9, worst
print("ok: %d maps of %s against %s, largest relative difference %.3e" % (n, b.rsplit("/", 1)[1], a.rsplit("/", 1)[1], worst))
PY
}

for np in 1 2 3; do run "$np" "np$np" "$src/tests/mpi/tiny_circles.yaml"; done
ranks_are np3 3 || { echo "FAIL: runs.tsv does not record 3 ranks"; exit 1; }
same np1 np2
same np1 np3

for np in 1 3; do
  run "$np" "one$np" "$src/tests/mpi/tiny_circles.yaml" --set scan.type=small_circles --set scan.circles.count=8 \
    --set scan.circles.interval_per_circle=false
done
same one1 one3

# Flagged samples (random and in chunks, keyed by the sample's index in the
# whole scan): the same flags, marginalised alike, on any process count.
flags=(--set scan.flags.random_fraction=0.05 --set scan.flags.chunk_fraction=0.05 --set scan.flags.chunk_samples=300
  --set scan.flags.glitch_k=1)
for np in 1 3; do run "$np" "flag$np" "$src/tests/mpi/tiny_circles.yaml" "${flags[@]}"; done
same flag1 flag3

# mpi.groups: 3 processes in 2 groups (of 2 and 1), the sweep's runs shared
# out between them, give the runs of one process; their maps agree to 1e-9
# (read with healpy where Debian's python3 has it).
log=$(logged_run 3 grp3 "$src/tests/mpi/tiny_circles.yaml" --set mpi.groups=2 --set output.maps=true)
# Group 1 solved runs 2 and 4: process 0 took them from the journal.
for r in 2 4; do
  grep -q "run $r/5: .*: solved by group 1 of 2" <<<"$log" || { echo "FAIL: run $r was not solved by group 1: $log"; exit 1; }
done
run 1 map1 "$src/tests/mpi/tiny_circles.yaml" --set output.maps=true
same np1 grp3
if /usr/bin/python3 -c 'import healpy' 2>/dev/null; then maps_agree map1 grp3 5; fi

# mpi.groups on Monte-Carlo series (issue 32): the realisations of a run are
# shared out over the groups (realisation k by group k mod G; under
# a_posteriori_cg every group solves realisation 0 for its own Z_D): 3
# processes in 2 groups, and 3 groups for 2 realisations (one group idle),
# give one process's iterations and residuals, and its maps within 1e-9.
shared=(--set noise.realisations=5 --set output.maps=true --set 'sweep.solver=[{preconditioner: bd, lambda_t: 128, tolerance: 1.0e-8}, {preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.5, lambda_t: 128, tolerance: 1.0e-8}]')
run 1 mc1 "$src/tests/mpi/tiny_circles.yaml" "${shared[@]}"
log=$(logged_run 3 mcgrp "$src/tests/mpi/tiny_circles.yaml" "${shared[@]}" --set mpi.groups=2)
for r in 1 2; do
  grep -q "run $r/2: .*: its 5 realisations solved by groups 0 to 1 of 2" <<<"$log" ||
    { echo "FAIL: run $r's realisations were not shared by the 2 groups: $log"; exit 1; }
done
! ls "$work/mcgrp/journal" | grep -q '\.part' || { echo "FAIL: parts left in the journal: $(ls "$work/mcgrp/journal")"; exit 1; }
same mc1 mcgrp
log=$(logged_run 3 mcgrp "$src/tests/mpi/tiny_circles.yaml" "${shared[@]}" --set mpi.groups=2 --resume)
grep -q "resume: 2 of 2 runs taken from the journal, 0 solved" <<<"$log" ||
  { echo "FAIL: the merged entries of the shared series were not resumed: $log"; exit 1; }
two=(--set noise.realisations=2 --set output.maps=true --set 'sweep.solver=[{preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.5, lambda_t: 128, tolerance: 1.0e-8}]')
run 1 mc2one "$src/tests/mpi/tiny_circles.yaml" "${two[@]}"
run 3 mc2grp "$src/tests/mpi/tiny_circles.yaml" "${two[@]}" --set mpi.groups=3
same mc2one mc2grp
# A series that refines Z_D solve by solve depends on its order: it is dealt
# whole to one group (run 1 to group 0's 2 processes, run 2 to group 1's
# one). Its Rayleigh–Ritz steps on unit directions give the residuals of one
# process (before the directions were scaled, 3.4e-6 apart).
refined='{preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.5, lambda_t: 128, tolerance: 1.0e-8, refine_solves'
series=(--set noise.realisations=4 --set output.maps=true --set "sweep.solver=[$refined: 1}, $refined: 2}]")
run 1 ref1 "$src/tests/mpi/tiny_circles.yaml" "${series[@]}"
log=$(logged_run 3 refgrp "$src/tests/mpi/tiny_circles.yaml" "${series[@]}" --set mpi.groups=2)
grep -q "run 2/2: .*: solved by group 1 of 2" <<<"$log" || { echo "FAIL: the refined series was not dealt whole: $log"; exit 1; }
same ref1 refgrp
maps_agree mc1 mcgrp 10
maps_agree mc2one mc2grp 2
maps_agree ref1 refgrp 8

set +e
msg=$(timeout 120 "$mpiexec" --oversubscribe --mca pml ob1 --mca btl self,vader -np 2 "$mapmaker" run \
  "$src/tests/mpi/tiny_circles.yaml" --set mpi.groups=3 --out "$work/toomany" 2>&1)
rc=$?
set -e
[ "$rc" = 2 ] && grep -q "mpi.groups: 3 groups on 2 process(es)" <<<"$msg" ||
  { echo "FAIL: 3 groups on 2 processes: exit $rc: $msg"; exit 1; }
echo "ok: more groups than processes is refused by name"

# A focal plane of 3 detectors (18 intervals, one detector with its own
# white noise, one with its own knee): the same on 1 and 3 processes.
detectors=(--set 'scan.detectors=[{}, {offset_deg: [0.5, 0], psi_deg: 30, sigma2_k2: 2.0e-9}, {offset_deg: [0, -0.5], fknee_hz: 0.3}]')
for np in 1 3; do run "$np" "det$np" "$src/tests/mpi/tiny_circles.yaml" "${detectors[@]}"; done
same det1 det3

timeout 120 "$mapmaker" --log-level warn export "$src/tests/mpi/tiny_circles.yaml" --set sweep= --set solver.lambda_t=128 --out "$work/exp" >/dev/null
printf 'name: imp\ninput: {dir: %s}\noutput: {plots: false}\nsweep:\n  solver:\n    - {preconditioner: bd, tolerance: 1.0e-8}\n    - {preconditioner: two_level, coarse_space: a_priori, tolerance: 1.0e-8}\n' \
  "$work/exp" >"$work/imp.yaml"
for np in 1 3; do run "$np" "sim$np" "$src/tests/mpi/tiny_circles.yaml" --set 'sweep.solver=[{preconditioner: bd, lambda_t: 128, tolerance: 1.0e-8}, {preconditioner: two_level, coarse_space: a_priori, lambda_t: 128, tolerance: 1.0e-8}]'; done
for np in 1 3; do run "$np" "imp$np" "$work/imp.yaml"; done
same sim1 imp1
same sim1 imp3
cmp -s "$work/sim1/history.tsv" "$work/imp1/history.tsv" || { echo "FAIL: the import on 1 process is not bit for bit the simulation"; exit 1; }

printf 'name: bad\nnoise: {fknee: 1}\n' >"$work/bad.yaml"
set +e
msg=$(timeout 120 "$mpiexec" --oversubscribe --mca pml ob1 --mca btl self,vader -np 3 "$mapmaker" check "$work/bad.yaml" 2>&1)
rc=$?
set -e
[ "$rc" -ne 0 ] || { echo "FAIL: a bad spec exited 0"; exit 1; }
n=$(grep -c "noise.fknee: unknown key" <<<"$msg" || true)
[ "$n" -eq 1 ] || { echo "FAIL: the spec error was printed $n times"; echo "$msg"; exit 1; }
echo "ok: a spec error stops all 3 processes with one message (exit $rc)"

for np in 1 2 3; do
  set +e
  out=$(timeout 60 "$mpiexec" --oversubscribe --mca pml ob1 --mca btl self,vader -np "$np" "$mapmaker" check \
    "$src/tests/mpi/tiny_circles.yaml" 2>&1)
  rc=$?
  set -e
  [ "$rc" -eq 0 ] || { echo "FAIL: check on $np processes exited $rc (124: it hung)"; echo "$out"; exit 1; }
  n=$(grep -c ": valid, " <<<"$out" || true)
  [ "$n" -eq 1 ] || { echo "FAIL: check on $np processes printed its table $n times"; exit 1; }
done
echo "ok: check ends on 1, 2 and 3 processes with one table"
echo "1 passed, 0 failed"
