#!/usr/bin/env bash
# Runs a YAML whose sweep is [bd, two_level] and checks that the two-level run
# converges in at most 1.1× the iterations of the M_BD run (issue 15's bound),
# and, where the deflation guard ran, that ‖Qᵀr‖/‖r‖ stayed within 1e-8
# (issue 28).
# usage: never_loses.sh MAPMAKER FILE.yaml
set -euo pipefail
# One thread, as the regression baselines: the counts must not follow the machine's cores.
export OMP_NUM_THREADS=1
mapmaker=$1 yaml=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$mapmaker" run "$yaml" --out "$out" --set solver.threads=1 >"$out/log" 2>&1 || { cat "$out/log"; exit 1; }
awk -F'\t' '
  NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { it[$c["preconditioner"]] = $c["iterations"]; ok[$c["preconditioner"]] = $c["converged"]
    drift[$c["preconditioner"]] = $c["max_coarse_drift"] }
  END {
    printf "M_BD %s iterations (converged %s), two-level %s (converged %s)\n", it["bd"], ok["bd"], it["two_level"], ok["two_level"]
    if (ok["bd"] != "true") { print "M_BD did not converge: the test problem is wrong"; exit 1 }
    if (ok["two_level"] != "true") { print "FAIL: the two-level solve did not converge"; exit 1 }
    if (it["two_level"] > 1.1 * it["bd"]) { print "FAIL: more than 1.1x the M_BD iterations"; exit 1 }
    d = drift["two_level"]
    if (d != "-" && !(d + 0 <= 1e-8)) { print "FAIL: max ||Q^T r||/||r|| = " d " > 1e-8"; exit 1 }
  }' "$out/runs.tsv"
