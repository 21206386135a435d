#!/bin/bash
# The learner of a scaled-out run, as one Slurm job: sbatch deploy/slurm/learner.sbatch
#
# The run is a folder every node mounts (RZERO_RUN=/shared/runs/ttt or file:///shared/runs/ttt)
# or an object store (s3://BUCKET/PREFIX with the AWS_* variables; gs://, az:// likewise, see
# docs/scaleout.md); sbatch passes the submitting shell's variables on. Variables:
#   RZERO_RUN      the run's URL (required)
#   RZERO_GAME     the game of a new run (its preset), or
#   RZERO_CONFIG   a run configuration file (TOML) that every node can read
#   RZERO_BIN      the folder holding selfplay (default: selfplay from the PATH)
#   RZERO_LEARNER_ARGS  more flags (--iterations N, --hours H, --lease-seconds S, ...)
# The learner trains on the job's CPUs; resubmit it to resume the run (a new learner waits out
# the old one's lease). Slurm's SIGTERM at cancel or time limit stops it; the run loses at most
# the iteration in flight.
#SBATCH --job-name=rzero-learner
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --output=rzero-learner-%j.out
set -euo pipefail
: "${RZERO_RUN:?set RZERO_RUN to the run URL}"
selfplay=${RZERO_BIN:+$RZERO_BIN/}selfplay
args=(learner --run "$RZERO_RUN" --work "${TMPDIR:-/tmp}/rzero-learner-${SLURM_JOB_ID:-0}")
if [ -n "${RZERO_CONFIG:-}" ]; then
  args+=(--config "$RZERO_CONFIG")
elif [ -n "${RZERO_GAME:-}" ]; then
  args+=(--game "$RZERO_GAME")
fi
# shellcheck disable=SC2086
exec "$selfplay" "${args[@]}" ${RZERO_LEARNER_ARGS:-}
