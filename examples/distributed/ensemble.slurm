#!/bin/sh
# An ensemble over the ranks of an MPI job (docs/distributed.md): every rank
# runs --threads workers on its share; rank 0 writes the files, the bytes
# `fracdamp ensemble` writes for the same options.
#SBATCH --job-name=fracdamp
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=16
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
srun fracdamp-mpi ensemble --preset paper1 --samples 1000000 \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --out moments.csv --pdf pdf.csv --stats stats.csv
