#!/usr/bin/env bash
#SBATCH --job-name=mapmaker-scaling
#SBATCH --time=04:00:00
#SBATCH --exclusive
#SBATCH --output=mapmaker-scaling-%j.log
# The paper's scaling studies (figures 8–10) on a Slurm cluster: one batch job
# that runs scripts/scaling.sh inside its allocation for 1, 2, 4, … processes up
# to the job's task count (or the counts given), with srun as the launcher, and
# leaves the gathered tables and plots in OUT (scaling.tsv, speedup.tsv, the
# PNGs). Submit it from the repository root of a built checkout (the build's
# bin/ on a shared file system):
#
#   sbatch --nodes=64 --ntasks-per-node=4 --cpus-per-task=6 \
#     scripts/scaling_slurm.sh experiments/paper_size/fig8_strong.yaml
#   sbatch --nodes=64 --ntasks-per-node=4 --cpus-per-task=6 \
#     scripts/scaling_slurm.sh --weak 16 experiments/paper_size/fig8_weak.yaml
#
# The paper's own runs went to 2048 processes of 6 threads (Hopper). Each
# process runs --cpus-per-task OpenMP threads (solver.threads: auto reads
# OMP_NUM_THREADS, which this script sets from SLURM_CPUS_PER_TASK). A job that
# is killed or times out resumes where it stopped when submitted again with
# the same arguments (every run goes through mapmaker run --resume).
#
# usage: sbatch [sbatch options] scripts/scaling_slurm.sh [--weak K] [--groups G] FILE.yaml ["COUNTS"] [OUT]
#   --weak K  weak scaling, K circles per process (as scripts/scaling.sh)
#   --groups G  the processes in G groups sharing the sweep's runs (as scripts/scaling.sh)
#   COUNTS    process counts (default: 1 2 4 … up to the job's SLURM_NTASKS)
#   OUT       default results/scaling_<name of FILE>
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-$(dirname "$0")/..}"
weak=() groups=()
while true; do
  case "${1:-}" in
    --weak) weak=(--weak "$2"); shift 2 ;;
    --groups) groups=(--groups "$2"); shift 2 ;;
    *) break ;;
  esac
done
case "${1:-}" in ''|-h|--help) sed -n 6,28p "$0"; exit 2 ;; esac
file=$1
tasks=${SLURM_NTASKS:-1}
if [ -n "${2:-}" ]; then
  counts=$2
else
  counts="" n=1
  while [ "$n" -le "$tasks" ]; do counts+="$n "; n=$((n * 2)); done
fi
out=${3:-results/scaling_$(basename "$file" .yaml)}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-${OMP_NUM_THREADS:-1}}
echo "scaling_slurm: $file over \"$counts\" processes × $OMP_NUM_THREADS threads into $out (job ${SLURM_JOB_ID:-none})"
bash scripts/scaling.sh "${weak[@]}" "${groups[@]}" --resume --mpirun "srun --ntasks={n} --cpus-per-task=$OMP_NUM_THREADS --cpu-bind=cores" \
  "$file" "$counts" "$out"
