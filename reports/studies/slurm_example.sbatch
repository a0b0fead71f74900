#!/bin/bash
# Slurm job array: one montecarlo shard per array task, then one merge job.
#   sbatch --array=0-15 reports/studies/slurm_example.sbatch reports/studies/imu_noise.yaml mc/imu_noise
#   # when all tasks are done:
#   gpeio merge --out mc/imu_noise/merged mc/imu_noise/shard_*
#   gpeio report mc/imu_noise/merged
# Shards are deterministic (run index % N == I), so a task that is re-queued or re-submitted
# resumes its own shard: finished runs (a row in results.jsonl) are skipped.
#SBATCH --job-name=gpeio-mc
#SBATCH --cpus-per-task=4
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=gpeio-mc-%A_%a.log
#SBATCH --requeue
set -euo pipefail
STUDY=${1:?study file}
OUT=${2:?output root}
GPEIO=${GPEIO:-gpeio}
N=${SLURM_ARRAY_TASK_COUNT:?submit with --array=0-(N-1)}
I=${SLURM_ARRAY_TASK_ID:?}
# poster/room scenes read textures from the shared data folder
export GPEIO_SHARED_DATA=${GPEIO_SHARED_DATA:-$PWD/../shared/data}
# SIGTERM (time limit, preemption) stops the children cleanly; rerun resumes.
exec "$GPEIO" montecarlo --study "$STUDY" --out "$OUT/shard_$I" --shard "$I/$N" \
     --jobs "${SLURM_CPUS_PER_TASK:-1}"
