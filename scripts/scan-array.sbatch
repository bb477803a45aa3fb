#!/bin/bash
# A scan (stsp robot-scan or stsp scan) as a Slurm job array: task i of n
# computes shard i/n (the grid lines l with l % n == i - 1) into its own row
# file, resumable if the task is requeued; a dependent job merges the shards
# into the table an unsharded run writes, byte for byte.
#
#   sbatch --array=1-8 scripts/scan-array.sbatch            # the shards
#   sbatch --dependency=afterok:<jobid> --export=ALL,STSP_MERGE=8 \
#          scripts/scan-array.sbatch                        # the merge
#
# Without Slurm, STSP_LOCAL_SHARDS=n runs the n shards one after another and
# merges them (the check that sharding does not change the table).
#
# STSP_SCAN holds the scan's arguments (default: the 16 x 16 robot grid at
# U_max = 1); STSP_OUT the merged file; STSP_BIN the stsp binary.
#SBATCH --job-name=stsp-scan
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=stsp-scan-%A_%a.log
set -euo pipefail

STSP_BIN=${STSP_BIN:-stsp}
STSP_SCAN=${STSP_SCAN:-"robot-scan --w0 150:300:16 --z0 300:700:16 --umax 1 --settle 100 --measure 100"}
STSP_OUT=${STSP_OUT:-scan.csv}
read -r -a scan <<< "$STSP_SCAN"
shard_file() { echo "${STSP_OUT%.csv}.shard-$1-of-$2.csv"; }

run_shard() {  # i n threads
  "$STSP_BIN" "${scan[@]}" --shard "$1/$2" --threads "$3" --resume --progress never \
    -o "$(shard_file "$1" "$2")"
}

merge() {  # n
  local files=()
  for ((i = 1; i <= $1; i++)); do files+=("$(shard_file "$i" "$1")"); done
  "$STSP_BIN" "${scan[0]}" --merge "${files[@]}" -o "$STSP_OUT"
}

if [[ -n "${STSP_LOCAL_SHARDS:-}" ]]; then
  for ((i = 1; i <= STSP_LOCAL_SHARDS; i++)); do run_shard "$i" "$STSP_LOCAL_SHARDS" 1; done
  merge "$STSP_LOCAL_SHARDS"
elif [[ -n "${STSP_MERGE:-}" ]]; then
  merge "$STSP_MERGE"
else
  : "${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N), or set STSP_LOCAL_SHARDS}"
  run_shard "$SLURM_ARRAY_TASK_ID" "${SLURM_ARRAY_TASK_COUNT:?}" "${SLURM_CPUS_PER_TASK:-1}"
fi
