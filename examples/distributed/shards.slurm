#!/bin/sh
# A job array of shards, then their merge (docs/distributed.md). Submit:
#   jid=$(sbatch --parsable shards.slurm)
#   sbatch --dependency=afterok:$jid --wrap \
#       'fracdamp merge --out moments.csv --pdf pdf.csv --stats stats.csv part-*.fdp'
# A pre-empted task is simply resubmitted: its shard is recomputed whole.
#SBATCH --job-name=fracdamp-shards
#SBATCH --array=1-50
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
fracdamp ensemble --preset paper1 --samples 1000000 --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$SLURM_ARRAY_TASK_ID/50" --partial "part-$SLURM_ARRAY_TASK_ID.fdp"
