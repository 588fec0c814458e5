#!/usr/bin/env bash
# Strong and weak scaling studies (paper figures 8–10) on this machine or a
# cluster node: runs one experiment under mpirun for each process count, then
# gathers the runs.tsv files into one table with the process count in front and
# draws time per iteration (with its breakdown) and solve time against processes.
#
# usage: scripts/scaling.sh [--weak CIRCLES_PER_PROCESS] [--mpirun "CMD"] [--resume] [--reuse DIR] [--repeats R]
#                          [--groups G] FILE.yaml "1 2 4 ..." [OUT]
#   --weak K   grow the problem with the processes: scan.circles.count = K × N
#   --mpirun   the launcher; {n} in it stands for the process count, else "-np N" is
#              appended (default: mpirun --oversubscribe; on Slurm: "srun -n {n}",
#              as scripts/scaling_slurm.sh does)
#   --resume   keep the runs each OUT/npN/ journal already holds (mapmaker run --resume)
#   --reuse D  take the runs that another scaling study's D/npN/ journal holds with the
#              very same spec (mapmaker run --reuse), e.g. the weak study's N-process
#              problem that is the strong study's
#   --repeats R  run each process count R times (OUT/npN/, then OUT/npN_rep2/ …), so
#              that timings can be quoted as medians with their spread (default 1)
#   --groups G split each count's N processes into min(G, N) groups, each solving its
#              share of the sweep's runs (mpi.groups; docs/experiments.md)
#   OUT        default results/scaling_<name of FILE>
# Writes OUT/npN/ per count, OUT/scaling.tsv (a row per run and repeat), OUT/speedup.tsv (two-level over BD
# per process count), OUT/scaling_time.png, OUT/scaling_breakdown.png and
# OUT/scaling_speedup.png.
set -euo pipefail
cd "$(dirname "$0")/.."
weak="" launcher="mpirun --oversubscribe" resume=() reuse="" repeats=1 groups=1
while [ $# -gt 0 ]; do
  case "$1" in
    --weak) weak=$2; shift 2 ;;
    --mpirun) launcher=$2; shift 2 ;;
    --resume) resume=(--resume); shift ;;
    --reuse) reuse=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --groups) groups=$2; shift 2 ;;
    -h|--help) sed -n 2,25p "$0"; exit 0 ;;
    *) break ;;
  esac
done
[ $# -ge 2 ] || { sed -n 2,25p "$0"; exit 2; }
[[ $repeats =~ ^[1-9][0-9]*$ ]] || { echo "scaling: --repeats needs a count >= 1, got '$repeats'" >&2; exit 2; }
[[ $groups =~ ^[1-9][0-9]*$ ]] || { echo "scaling: --groups needs a count >= 1, got '$groups'" >&2; exit 2; }
file=$1 counts=$2
out=${3:-results/scaling_$(basename "$file" .yaml)}
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
build/bin/mapmaker check "$file" >/dev/null
first=1
for n in $counts; do
  for rep in $(seq 1 "$repeats"); do
    dir=$out/np$n
    [ "$rep" -gt 1 ] && dir=$out/np${n}_rep$rep
    extra=()
    [ -n "$weak" ] && extra=(--set "scan.circles.count=$((weak * n))")
    [ "$groups" -gt 1 ] && extra+=(--set "mpi.groups=$((groups < n ? groups : n))")
    # Repeat k takes the runs of the other study's repeat k (the same problem, measured once).
    [ -n "$reuse" ] && [ -d "$reuse/$(basename "$dir")/journal" ] && extra+=(--reuse "$reuse/$(basename "$dir")")
    echo "scaling: $n process(es), repeat $rep of $repeats" >&2
    if [[ $launcher == *"{n}"* ]]; then launch=${launcher//\{n\}/$n}; else launch="$launcher -np $n"; fi
    # shellcheck disable=SC2086
    $launch build/bin/mapmaker --log-level warn run "$file" --out "$dir" --set output.plots=false "${extra[@]}" "${resume[@]}" >/dev/null
    if [ $first = 1 ]; then
      { printf 'processes\trepeat\t'; head -1 "$dir/runs.tsv"; } >"$out/scaling.tsv.tmp"
      first=0
    fi
    tail -n +2 "$dir/runs.tsv" | sed "s/^/$n\t$rep\t/" >>"$out/scaling.tsv.tmp"
  done
done
mv "$out/scaling.tsv.tmp" "$out/scaling.tsv"
# Columns of scaling.tsv (1-based): 1 processes, 2 repeat, then runs.tsv's shifted by two.
col() { head -1 "$out/scaling.tsv" | tr '\t' '\n' | grep -nx "$1" | cut -d: -f1; }
pre=$(col preconditioner) cs=$(col coarse_space) it=$(col iter_s) so=$(col solve_s) su=$(col setup_s)
dp=$(col depoint_ms) nz=$(col noise_ms) pt=$(col point_ms) rd=$(col reduce_ms) pc=$(col precond_ms)
# Speed-up of the two-level runs over BD at each process count (figure 9):
# solve time alone, and with each one's set-up (preconditioner and coarse space).
awk -F'\t' -v pre="$pre" -v so="$so" -v su="$su" '
  NR > 1 {
    n = $1
    # The first repeat of each count: the speed-ups of one measurement.
    if ($pre == "bd" && !(n in bd)) { bd[n] = $so; bds[n] = $so + $su }
    if ($pre == "two_level" && !(n in tl)) { tl[n] = $so; tls[n] = $so + $su }
    if (!(n in seen)) { seen[n] = 1; order[++k] = n }
  }
  END {
    print "processes\tbd_solve_s\ttwo_level_solve_s\tspeedup_solve\tspeedup_with_setup"
    for (i = 1; i <= k; ++i) {
      n = order[i]
      if ((n in bd) && (n in tl) && tl[n] > 0)
        printf "%s\t%s\t%s\t%.3f\t%.3f\n", n, bd[n], tl[n], bd[n] / tl[n], bds[n] / tls[n]
    }
  }' "$out/scaling.tsv" >"$out/speedup.tsv"

if command -v gnuplot >/dev/null; then
  (cd "$out" && gnuplot <<GP
set encoding utf8
set terminal pngcairo size 1000,600 font 'Sans,11'
set datafile separator '\t'
set key outside right noenhanced
set logscale x 2
set xlabel 'processes'
set grid
set output 'scaling_time.png'
set title 'Solve and set-up time against processes (first repeat)'
set ylabel 'seconds'
set logscale y
plot 'scaling.tsv' skip 1 using 1:(column(2) == 1 && strcol($pre) eq 'bd' ? column($so) : NaN) with linespoints lw 2 title 'solve, BD', \
     '' skip 1 using 1:(column(2) == 1 && strcol($pre) eq 'two_level' ? column($so) : NaN) with linespoints lw 2 title 'solve, two-level', \
     '' skip 1 using 1:(column(2) == 1 && column($su) > 0 ? column($su) : NaN) with points pt 6 title 'set-up (each run)'
set output 'scaling_breakdown.png'
set title 'Time per A·x (BD runs) and per preconditioner application'
set ylabel 'ms'
bd(c) = column(2) == 1 && strcol($pre) eq 'bd' ? column(c) : NaN
tl(c) = column(2) == 1 && strcol($pre) eq 'two_level' ? column(c) : NaN
plot 'scaling.tsv' skip 1 using 1:(bd($dp)) with linespoints lw 2 title 'de-pointing', \
     '' skip 1 using 1:(bd($nz)) with linespoints lw 2 title 'N⁻¹ (FFTs)', \
     '' skip 1 using 1:(bd($pt)) with linespoints lw 2 title 'pointing', \
     '' skip 1 using 1:(bd($rd) > 0 ? bd($rd) : NaN) with linespoints lw 2 title 'reduction', \
     '' skip 1 using 1:(bd($pc)) with linespoints lw 2 title 'M_BD', \
     '' skip 1 using 1:(tl($pc)) with linespoints lw 2 title 'two-level M'
set output 'scaling_speedup.png'
set title 'Speed-up of the two-level preconditioner over BD'
set ylabel 'BD time / two-level time'
unset logscale y
set yrange [0:*]
plot 'speedup.tsv' skip 1 using 1:4 with linespoints lw 2 title 'solve', \
     '' skip 1 using 1:5 with linespoints lw 2 title 'solve + set-up', 1 with lines dt 2 notitle
GP
  ) || echo "scaling: warning: gnuplot failed, the plots may be missing; the tables are written" >&2
fi
echo "table: $out/scaling.tsv"
echo "speed-up: $out/speedup.tsv"
