#!/usr/bin/env bash
# A design study as a Slurm array job: array task K of N runs shard K/N of the study (every
# N-th point from K) and writes its part; a second job, run once every task has finished,
# merges the parts into the study's table (the same, bit for bit, as one machine's run).
#
# Submit both from the folder the parts go under (the array's size is the shard count;
# number it from 0):
#
#   jid=$(sbatch --parsable --array=0-3 scripts/slurm-study.sbatch)
#   sbatch --dependency=afterok:$jid scripts/slurm-study.sbatch merge "$jid"
#
# The study and its options come from the environment, which sbatch passes on:
#   STUDY        the study (sections, gear, regen, …; default sections)
#   STUDY_ARGS   its other options, the same for every task (e.g. "--design car.json --seeds 3")
#   MILEAGE      the mileage binary (default: mileage on PATH); every task and the merge
#                must use the same build
#   SHARDS       the folder of the parts (default shards/JOBID, under the submit folder)
# The merge writes SHARDS/table.csv and prints the table to its output file
# (slurm-JOBID.out); each task's summary is in mileage-study-JOBID_K.out.
#SBATCH --job-name=mileage-study
#SBATCH --cpus-per-task=2
#SBATCH --output=mileage-study-%A_%a.out
set -euo pipefail

MILEAGE=${MILEAGE:-mileage}
STUDY=${STUDY:-sections}
read -r -a extra <<< "${STUDY_ARGS:-}"

if [ "${1:-}" = merge ]; then
  job=${2:?"merge needs the array job's id: slurm-study.sbatch merge JOBID"}
  dir=${SHARDS:-shards/$job}
  shopt -s nullglob
  parts=("$dir"/part-*.json)
  if [ ${#parts[@]} -eq 0 ]; then
    echo "no parts in $dir: did the array job $job write any?" >&2
    exit 1
  fi
  exec "$MILEAGE" study merge "${parts[@]}" --csv "$dir/table.csv"
fi

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "not an array task: submit with sbatch --array=0-(N-1), see the top of this script" >&2
  exit 1
fi
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] \
  || [ "${SLURM_ARRAY_TASK_MAX:-}" != $((SLURM_ARRAY_TASK_COUNT - 1)) ]; then
  echo "the array is numbered ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX} with ${SLURM_ARRAY_TASK_COUNT} tasks: number it 0 to N-1, as --array=0-3 does" >&2
  exit 1
fi
dir=${SHARDS:-shards/$SLURM_ARRAY_JOB_ID}
mkdir -p "$dir"
exec "$MILEAGE" study "$STUDY" "${extra[@]}" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --out "$dir/part-$SLURM_ARRAY_TASK_ID.json"
