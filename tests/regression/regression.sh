#!/usr/bin/env bash
# Regression benchmarks (ctest label `regression`, docs/regression.md): small
# fixed-seed experiments whose iteration counts, converged flags and coarse-space
# dimensions must equal the checked-in baseline exactly. One process, one
# thread and FFTW ESTIMATE plans make the runs deterministic, so any change in
# a count means the arithmetic of a solve changed: a deliberate change is
# recorded with scripts/refresh_regression_baseline.sh, anything else is a bug.
# Time per iteration is appended to a timings table and never asserted (the
# shared CI machines are too noisy for a time limit).
#
# usage: regression.sh check   MAPMAKER BASELINE TIMINGS BUILD_TYPE YAML...
#        regression.sh refresh MAPMAKER BASELINE YAML...
# A YAML's key in the baseline is its file name without .yaml (grid.yaml: grid).
set -euo pipefail
# The baselines are one-thread counts: solver.threads: auto would otherwise
# follow the machine's cores, and the threads' partial sums move the last bits.
export OMP_NUM_THREADS=1

mode=$1 mapmaker=$2 baseline=$3
shift 3
if [ "$mode" = check ]; then
  timings=$1 build_type=$2
  shift 2
elif [ "$mode" != refresh ]; then
  echo "regression.sh: expected check or refresh, got '$mode'" >&2
  exit 2
fi
[ $# -gt 0 ] || { echo "regression.sh: no experiment files given" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
header='experiment	run	preconditioner	coarse_space	variant	dim_z	iterations	converged	label'

# The compared columns of one experiment's runs.tsv, picked by name (the
# column order of runs.tsv may grow), prefixed by the experiment's key.
rows_of() {  # rows_of KEY RUNS_TSV
  awk -F'\t' -v OFS='\t' -v key="$1" '
    NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    { print key, $c["run"], $c["preconditioner"], $c["coarse_space"], $c["variant"], $c["dim_z"],
            $c["iterations"], $c["converged"], $c["label"] }' "$2"
}

run_one() {  # run_one YAML → prints its rows; leaves runs.tsv in $work/KEY
  local yaml=$1 key
  key=$(basename "$yaml" .yaml)
  "$mapmaker" --log-level warn run "$yaml" --out "$work/$key" >/dev/null
  rows_of "$key" "$work/$key/runs.tsv"
}

if [ "$mode" = refresh ]; then
  {
    echo "$header"
    for yaml in "$@"; do run_one "$yaml"; done
  } >"$work/baseline.tsv"
  mv "$work/baseline.tsv" "$baseline"
  echo "wrote $baseline ($(($(wc -l <"$baseline") - 1)) runs)"
  exit 0
fi

# check: every run of every file against its baseline row, one message per difference.
commit=$(git -C "$(dirname "$baseline")" rev-parse --short HEAD 2>/dev/null || echo unknown)
git -C "$(dirname "$baseline")" diff --quiet HEAD 2>/dev/null || commit="$commit+dirty"
failed=0
for yaml in "$@"; do
  key=$(basename "$yaml" .yaml)
  run_one "$yaml" >"$work/$key.rows"
  awk -F'\t' -v key="$key" 'NR > 1 && $1 == key' "$baseline" >"$work/$key.base"
  if [ ! -s "$work/$key.base" ]; then
    echo "FAIL: $key: no rows in $baseline (new experiment? run scripts/refresh_regression_baseline.sh)"
    failed=1
    continue
  fi
  # Join on the run index; compare the configuration, then the counts.
  awk -F'\t' -v key="$key" -v base="$baseline" '
    FNR == NR { b[$2] = $0; next }
    {
      if (!($2 in b)) { printf "FAIL: %s run %s (%s): not in %s\n", key, $2, $9, base; bad = 1; next }
      split(b[$2], e, "\t"); seen[$2] = 1
      if ($3 != e[3] || $4 != e[4] || $5 != e[5] || $9 != e[9]) {
        printf "FAIL: %s run %s: the run changed: now %s/%s/%s \"%s\", baseline %s/%s/%s \"%s\"\n",
               key, $2, $3, $4, $5, $9, e[3], e[4], e[5], e[9]; bad = 1; next
      }
      row_bad = 0
      if ($7 != e[7]) { printf "FAIL: %s run %s (%s): iterations %s, baseline %s\n", key, $2, $9, $7, e[7]; row_bad = 1 }
      if ($8 != e[8]) { printf "FAIL: %s run %s (%s): converged %s, baseline %s\n", key, $2, $9, $8, e[8]; row_bad = 1 }
      if ($6 != e[6]) { printf "FAIL: %s run %s (%s): dim_z %s, baseline %s\n", key, $2, $9, $6, e[6]; row_bad = 1 }
      if (row_bad) bad = 1
      else printf "ok: %s run %s (%s): %s iterations, converged %s, dim_z %s\n", key, $2, $9, $7, $8, $6
    }
    END {
      for (r in b) if (!(r in seen)) { printf "FAIL: %s run %s: in %s but not run\n", key, r, base; bad = 1 }
      exit bad
    }' "$work/$key.base" "$work/$key.rows" || failed=1

  # Timings: appended, never compared. flock: ctest -j runs the files side by side.
  mkdir -p "$(dirname "$timings")"
  (
    flock 9
    [ -s "$timings" ] || printf 'date\tcommit\tbuild_type\thost\texperiment\trun\tlabel\tthreads\tranks\titerations\tsolve_s\titer_s\n' >>"$timings"
    awk -F'\t' -v OFS='\t' -v d="$(date -u +%Y-%m-%dT%H:%M:%SZ)" -v commit="$commit" -v bt="$build_type" \
        -v host="$(hostname)" -v key="$key" '
      NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
      { print d, commit, bt, host, key, $c["run"], $c["label"], $c["threads"], $c["ranks"], $c["iterations"],
              $c["solve_s"], $c["iter_s"] }' "$work/$key/runs.tsv" >>"$timings"
  ) 9>>"$timings.lock"
done
[ "$failed" -eq 0 ] && echo "timings appended to $timings"
exit "$failed"
