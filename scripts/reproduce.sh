#!/usr/bin/env bash
# Runs every study of the paper (experiments/paper/*.yaml, docs/method.md)
# and writes docs/reproduction.md: for table 1 and figures 1–11, the plots and
# the paper's claims beside the values measured here, with verdicts.
# About 11 minutes on this 2-core machine (666 s when last run; results/reproduce/times.tsv has each study's).
#
# usage: scripts/reproduce.sh [--paper-size | --paper-size-50hz | --regime] [--only "fig3 fig7 …"]
#                              [--report-only] [--processes "1 2"] [--repeats R]
#   --paper-size   the paper-size profile instead (experiments/paper_size/*.yaml):
#                  figures 3, 5 and 8–10 at the paper's size and in its regime (10⁶
#                  samples a circle, nside 512, the first K = 32 and 128 of 2048
#                  consecutive circles, 3°/s), and the scan-speed study; resumed
#                  from the runs already done after a kill (every run goes through --resume)
#   --paper-size-50hz  the earlier paper-size profile (experiments/paper_size_50hz/:
#                  0.144°/s, K circles spread over 180°, a regime that is not the
#                  paper's), into results/*_paper_size_50hz/; 107 minutes when last run
#   --regime       the regime map instead (experiments/regime/*.yaml: grid, small
#                  circles, big circles), written to docs/regime.md; about 1 hour
#                  on 2 cores, resumed like the paper-size profile
#   --only         run just these studies (names of the profile's YAML files,
#                  fig8 for both scaling studies), then rewrite the report
#   --report-only  rewrite the report from the results already there
#   --processes    process counts of the scaling studies (default "1 2")
#   --repeats      runs of each scaling point, so that timings are medians with their
#                  spread (default 3 for --paper-size, else 1)
# Each study writes results/<name>/ (results/<name>_paper_size/ for the
# paper-size profile, results/regime_<name>/ for the regime map); the log of
# each run is results/reproduce/<name>.log, and the time of each study (with
# the 15-minute load average at its end) is appended to results/reproduce/times.tsv.
set -euo pipefail
cd "$(dirname "$0")/.."
only="" report_only=0 processes="1 2" paper_size=0 regime=0 repeats=""
while [ $# -gt 0 ]; do
  case "$1" in
    --only) only=$2; shift 2 ;;
    --report-only) report_only=1; shift ;;
    --processes) processes=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --paper-size) paper_size=1; shift ;;
    --paper-size-50hz) paper_size=2; shift ;;
    --regime) regime=1; shift ;;
    -h|--help) sed -n 2,28p "$0"; exit 0 ;;
    *) echo "reproduce: unknown argument '$1'" >&2; sed -n 2,28p "$0" >&2; exit 2 ;;
  esac
done
[ -x build/bin/mapmaker ] && [ -x build/bin/mapmaker-report ] || bash scripts/setup.sh
[ $paper_size != 0 ] && [ $regime = 1 ] && { echo "reproduce: --paper-size and --regime are two profiles: give one" >&2; exit 2; }
prefix=""
if [ $regime = 1 ]; then
  studies=(grid small_circles big_circles) dir=experiments/regime suffix="" resume=(--resume) prefix=regime_
elif [ $paper_size = 1 ]; then
  # Most telling first: a kill late in the budget loses the least.
  studies=(fig3 fig3_slow fig5 fig3_reuse fig8 scan_speed fig3_k128) dir=experiments/paper_size suffix=_paper_size resume=(--resume) weak=16
elif [ $paper_size = 2 ]; then
  studies=(fig3 fig8 fig3_slow fig5 fig3_reuse fig3_krylov) dir=experiments/paper_size_50hz suffix=_paper_size_50hz resume=(--resume) weak=16
else
  studies=(table1 fig1 fig2 fig11 fig4 fig6 fig7 fig3 fig3_length fig5 fig8)
  dir=experiments/paper suffix="" resume=() weak=64
fi
[ -n "$repeats" ] || { [ $paper_size = 1 ] && repeats=3 || repeats=1; }
mkdir -p results/reproduce
wanted() { [ -z "$only" ] || [[ " $only " == *" $1 "* ]]; }
if [ $report_only = 0 ]; then
  for s in "${studies[@]}"; do
    wanted "$s" || continue
    start=$(date +%s)
    echo "reproduce: $prefix$s$suffix ($(date +%H:%M:%S))" >&2
    if [ "$s" = fig8 ]; then
      bash scripts/scaling.sh "${resume[@]}" --repeats "$repeats" "$dir/fig8_strong.yaml" "$processes" "results/scaling_fig8_strong$suffix" \
        >"results/reproduce/fig8_strong$suffix.log" 2>&1
      # The weak study's runs that are the strong study's (the same problem on
      # the same processes, e.g. K = 2 × 16 circles on 2) are taken from it.
      bash scripts/scaling.sh "${resume[@]}" --repeats "$repeats" --reuse "results/scaling_fig8_strong$suffix" --weak $weak \
        "$dir/fig8_weak.yaml" "$processes" "results/scaling_fig8_weak$suffix" \
        >"results/reproduce/fig8_weak$suffix.log" 2>&1
    else
      name=$prefix$s$suffix
      build/bin/mapmaker run "$dir/$s.yaml" "${resume[@]}" --out "results/$name" >"results/reproduce/$name.log" 2>&1 ||
        { echo "reproduce: $name failed, see results/reproduce/$name.log" >&2; exit 1; }
    fi
    # The load says how far the study's times can be trusted on a shared machine.
    printf '%s\t%s\t%s\t%s\n' "$(date -Iseconds)" "$prefix$s$suffix" "$(($(date +%s) - start))" \
      "$(cut -d' ' -f3 /proc/loadavg 2>/dev/null || echo -)" >>results/reproduce/times.tsv
  done
fi
if [ $regime = 1 ]; then
  build/bin/mapmaker-report --regime --results results --out docs/regime.md --figures docs/figures/regime
else
  build/bin/mapmaker-report --results results --out docs/reproduction.md --figures docs/figures/reproduction
fi
