#!/bin/bash
# The actors of a scaled-out run, as a Slurm job array: one actor per array task.
#   sbatch --array=1-16 deploy/slurm/actors.sbatch
#
# Variables (sbatch passes the submitting shell's on): RZERO_RUN (required), the run's URL as
# for learner.sbatch; RZERO_BIN, the folder holding selfplay; RZERO_ACTOR_ARGS, more flags
# (--games N, ...). Each task plays on its CPUs (--cpus-per-task, one thread each) under the
# name ARRAYJOB-TASK, waits for the run if the learner has not created it yet, and ends when the
# run's budget is spent. A cancelled or failed task loses only the games it was playing; the
# others go on, and a task resubmitted (or requeued) carries on under its name.
#SBATCH --job-name=rzero-actors
#SBATCH --array=1-4
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --output=rzero-actor-%A_%a.out
set -euo pipefail
: "${RZERO_RUN:?set RZERO_RUN to the run URL}"
selfplay=${RZERO_BIN:+$RZERO_BIN/}selfplay
id=${SLURM_ARRAY_JOB_ID:-${SLURM_JOB_ID:-0}}-${SLURM_ARRAY_TASK_ID:-0}
cache=${TMPDIR:-/tmp}/rzero-actor-$id
# shellcheck disable=SC2086
exec "$selfplay" actor --run "$RZERO_RUN" --id "$id" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --cache "$cache" ${RZERO_ACTOR_ARGS:-}
