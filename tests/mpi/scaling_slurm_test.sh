#!/usr/bin/env bash
# scripts/scaling_slurm.sh outside Slurm: a stand-in srun (mpirun with the
# --ntasks count; the other srun options are dropped) and the variables a job
# of 2 tasks × 1 CPU would set. Checks that it runs 1 and 2 processes by
# default, gathers both into scaling.tsv, passes the threads on, and that a
# second submission resumes every run from the journals.
# usage: scaling_slurm_test.sh MPIEXEC SOURCE_DIR   (SOURCE_DIR/build/bin/mapmaker built)
set -euo pipefail
mpiexec=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/bin"
cat >"$work/bin/srun" <<SH
#!/usr/bin/env bash
n=1 args=()
for a in "\$@"; do case "\$a" in --ntasks=*) n=\${a#--ntasks=} ;; --cpus-per-task=*|--cpu-bind=*) ;; *) args+=("\$a") ;; esac; done
exec "$mpiexec" --oversubscribe --mca pml ob1 --mca btl self,vader -np "\$n" "\${args[@]}"
SH
chmod +x "$work/bin/srun"
cat >"$work/tiny.yaml" <<YAML
name: tiny_scaling
scan: {type: big_circles, nside: 32, circles: {count: 4, revolutions: 4, samples_per_revolution: 1024}}
sky: {nside: 32}
solver: {lambda_t: 128, tolerance: 1.0e-6, coarse_space: a_priori}
output: {plots: false}
sweep:
  solver.preconditioner: [bd, two_level]
YAML
export PATH="$work/bin:$PATH" SLURM_NTASKS=2 SLURM_CPUS_PER_TASK=1 SLURM_SUBMIT_DIR=$src SLURM_JOB_ID=test
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
timeout 300 bash "$src/scripts/scaling_slurm.sh" "$work/tiny.yaml" "" "$work/out" >"$work/log" 2>&1 ||
  { cat "$work/log"; echo "FAIL: scaling_slurm.sh failed"; exit 1; }
grep -q 'over "1 2 " processes × 1 threads' "$work/log" || { cat "$work/log"; echo "FAIL: counts or threads"; exit 1; }
procs=$(tail -n +2 "$work/out/scaling.tsv" | cut -f1 | tr '\n' ' ')
[ "$procs" = "1 1 2 2 " ] || { echo "FAIL: scaling.tsv holds processes '$procs', want '1 1 2 2 '"; exit 1; }
ranks=$(head -1 "$work/out/scaling.tsv" | tr '\t' '\n' | grep -nx ranks | cut -d: -f1)
[ "$(tail -n +2 "$work/out/scaling.tsv" | cut -f"$ranks" | tr '\n' ' ')" = "1 1 2 2 " ] ||
  { echo "FAIL: the runs did not use 1 and 2 ranks"; exit 1; }
# Resubmitted, every run comes back from its journal: the timings, which a new
# solve would never repeat to the microsecond, stay as they were.
cp "$work/out/scaling.tsv" "$work/first.tsv"
timeout 300 bash "$src/scripts/scaling_slurm.sh" "$work/tiny.yaml" "" "$work/out" >"$work/log2" 2>&1 ||
  { cat "$work/log2"; echo "FAIL: the second submission failed"; exit 1; }
cmp -s "$work/first.tsv" "$work/out/scaling.tsv" ||
  { diff "$work/first.tsv" "$work/out/scaling.tsv"; echo "FAIL: the second submission solved again"; exit 1; }
# Weak scaling with 2 circles per process: its 2-process problem (4 circles)
# is the strong study's, so scaling.sh --reuse takes those runs from it (the
# same timings to the microsecond) and solves only the 1-process ones.
timeout 300 bash "$src/scripts/scaling.sh" --mpirun "srun --ntasks={n}" --weak 2 --reuse "$work/out" "$work/tiny.yaml" \
  "1 2" "$work/weak" >"$work/log3" 2>&1 || { cat "$work/log3"; echo "FAIL: the weak study failed"; exit 1; }
iter=$(head -1 "$work/out/scaling.tsv" | tr '\t' '\n' | grep -nx iter_s | cut -d: -f1)
times() { awk -F'\t' -v n="$2" -v c="$iter" '$1 == n { printf "%s ", $c }' "$1"; }
[ "$(times "$work/weak/scaling.tsv" 2)" = "$(times "$work/out/scaling.tsv" 2)" ] ||
  { echo "FAIL: the weak 2-process runs were solved again, not taken from the strong study"; exit 1; }
[ "$(times "$work/weak/scaling.tsv" 1)" != "$(times "$work/out/scaling.tsv" 1)" ] ||
  { echo "FAIL: the weak 1-process runs (2 circles) match the strong ones (4 circles)"; exit 1; }
echo "ok: scaling_slurm.sh ran 1 and 2 processes and resumed both on resubmission; scaling.sh --reuse took the weak study's runs that are the strong study's"
