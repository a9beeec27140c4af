#!/usr/bin/env bash
# Runs a planned softloop experiment (softloop-experiment plan ... --results-dir DIR) on a Slurm cluster: the
# trainings as one job array, the points as a second array that starts when every training succeeded, and the
# report (results.csv, plots, report.md) when every point has finished. DIR must be on a file system every node
# sees; every node runs the same build (the job lists name build/bin/softloop-run by its absolute path).
# Usage:  deploy/slurm/experiment-array.sh DIR [sbatch options, e.g. --partition=cpu --time=01:00:00]
# Each array task runs line $SLURM_ARRAY_TASK_ID of the job list (one softloop-run, 2 CPUs).
set -euo pipefail
dir=$(cd "${1:?usage: experiment-array.sh RESULTS_DIR [sbatch options]}" && pwd)
shift
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
train=$dir/jobs/train.jobs points=$dir/jobs/points.jobs
[ -f "$points" ] || { echo "experiment-array: $points: no such file (run softloop-experiment plan first)" >&2; exit 2; }
task='eval "$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$0")"'
submit() {  # LIST DEPENDENCY [sbatch options] -> job id
  local list=$1 dep=$2 n; shift 2
  n=$(grep -c . "$list" || true)
  [ "$n" -gt 0 ] || return 0
  sbatch --parsable --array=1-"$n" --cpus-per-task=2 --output="$dir/jobs/slurm-%A_%a.log" ${dep:+--dependency=$dep} "$@" \
    --wrap "bash -c '$task' $list"
}
t=$(submit "$train" "" "$@")
p=$(submit "$points" "${t:+afterok:$t}" "$@")
sbatch --parsable ${p:+--dependency=afterany:$p} --output="$dir/jobs/slurm-report.log" "$@" \
  --wrap "$root/build/bin/softloop-experiment report $dir"
echo "experiment-array: trainings ${t:-none}, points ${p:-none}; report in $dir/report.md when they finish"
