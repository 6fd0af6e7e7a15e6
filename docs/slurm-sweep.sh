#!/bin/bash
# A large pbi sweep as a Slurm job array: each array task runs one shard, a dependent job merges.
#
#   sbatch docs/slurm-sweep.sh                       # submits the array (16 shards)
#   sbatch --dependency=afterok:<ARRAY_JOB_ID> --wrap \
#     "pbi merge runs/shard-* --out runs/campaign"    # then merge once all shards are done
#
# The shards are disjoint, contiguous blocks of the sweep's jobs (subject, pace, repetition);
# `pbi merge` checks that all N shards of the same plan are there, each once, and writes the
# same sweep.csv, sweep.json, summary.csv and summary.json, byte for byte, as one unsharded run.
#SBATCH --job-name=pbi-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
#SBATCH --time=00:30:00
#SBATCH --output=runs/logs/shard-%a.out

set -euo pipefail
SHARDS=16
mkdir -p runs/logs
# `pbi` built once beforehand: cargo build --release -p pbi-cli (target/release/pbi on PATH).
pbi sweep docs/campaign.toml \
  --threads "${SLURM_CPUS_PER_TASK}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
  --out "runs/shard-${SLURM_ARRAY_TASK_ID}" \
  --quiet
