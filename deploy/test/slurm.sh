#!/usr/bin/env bash
# The Slurm scripts run for real on a one-node cluster of this machine: munged, slurmctld and
# slurmd, each with its own configuration, key, sockets and state in a temporary folder (the
# node is `hostname -s`, every daemon bound to 127.0.0.1). It submits deploy/slurm/learner.sbatch
# and deploy/slurm/actors.sbatch as a 2-task array on a tic-tac-toe run in a shared folder
# (file://), cancels one array task mid-run (scancel), and exits 0 only if the run still
# finished with nothing lost or doubled and its final network draws every game against perfect
# play (judged by `arena`). It stops the daemons it started and removes its files.
#
#   deploy/test/slurm.sh [BIN_DIR]   (from the repository root, as root; BIN_DIR holds a host
#                                     build of selfplay and arena: target/release)
#
# Installs Debian's slurm-wlm and munge if missing.
set -euo pipefail
cd "$(dirname "$0")/../.."
. deploy/test/lib.sh

apt_need slurmctld slurm-wlm munge
apt_need munged munge
bin=$(binaries "${1:-}")

tmp=$(mktemp -d)
pids=()
cleanup() {
  if [ -n "${SLURM_CONF:-}" ] && [ -n "${jobs_submitted:-}" ]; then
    # shellcheck disable=SC2086
    scancel $jobs_submitted 2>/dev/null || true
  fi
  local pid
  for pid in "${pids[@]}"; do
    kill "$pid" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do
    timeout 20 tail --pid="$pid" -f /dev/null 2>/dev/null || kill -9 "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munge, with its own key and socket.
mkdir -m 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/key"
# shellcheck disable=SC2094
munged --force --key-file "$tmp/munge/key" --socket "$tmp/munge/socket" \
  --pid-file "$tmp/munge/pid" --log-file "$tmp/munge/log" --seed-file "$tmp/munge/seed" \
  --foreground 2>>"$tmp/munge/log" &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge/socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge/socket" ] || fail "munged did not start: $(cat "$tmp/munge/log")"

# The cluster: this machine as its only node, on two free ports of 127.0.0.1. The node's CPUs
# and memory are declared (config_overrides, 4 CPUs on 2 cores) so that the learner and both
# actors run at once with the scripts' own requests (2 CPUs and 1 each).
node=$(hostname -s)
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/logs"
export SLURM_CONF=$tmp/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=rzerotest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
CommunicationParameters=NoInAddrAny,NoCtldInAddrAny
SlurmdParameters=config_overrides
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/logs/slurmctld.log
SlurmdLogFile=$tmp/logs/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=4 RealMemory=8000 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -f "$SLURM_CONF" 2>>"$tmp/logs/slurmctld.err" &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" 2>>"$tmp/logs/slurmd.err" &
pids+=($!)
for _ in $(seq 100); do
  grep -qE '^idle' <<<"$(sinfo -h -N -o %T 2>/dev/null)" && break
  sleep 0.2
done
grep -qE '^idle' <<<"$(sinfo -h -N -o %T)" || fail "the node is not up: $(tail -5 "$tmp"/logs/*.log)"
# Every daemon listens on 127.0.0.1 only.
if ss -ltnp | grep -E 'slurm(ctl)?d' | awk '{print $4}' | grep -vq '^127\.0\.0\.1:'; then
  fail "a daemon listens beyond 127.0.0.1: $(ss -ltnp | grep slurm)"
fi
log "cluster up: node $node; $(ss -ltnp | grep -cE 'slurm(ctl)?d') ports, all on 127.0.0.1"

# The run, in a folder the jobs share.
printf '%s' "$RUN_CONFIG" >"$tmp/config.toml"
export RZERO_RUN=file://$tmp/run RZERO_CONFIG=$tmp/config.toml RZERO_BIN=$bin
export RZERO_LEARNER_ARGS="--lease-seconds 4" RZERO_ACTOR_ARGS="--games 25"
started=$SECONDS
learner=$(sbatch --parsable -D "$tmp/logs" deploy/slurm/learner.sbatch)
actors=$(sbatch --parsable --array=1-2 -D "$tmp/logs" deploy/slurm/actors.sbatch)
jobs_submitted="$learner $actors"
log "submitted learner job $learner and actor array $actors (tasks 1-2)"
# Fails once a job has failed or the node has gone down.
alive() {
  [ -z "$(squeue -h -t F,NF,OOM,BF -o %i)" ] && ! grep -qE 'down|drain' <<<"$(sinfo -h -N -o %T)"
}
wait_for_iteration "$tmp/run" 2 600 alive
squeue -h -o '%i %j %T' >&2
scancel "${actors}_2"
log "cancelled array task ${actors}_2"
# The learner's job finishes; so do the remaining actor's, once they see the run is over.
for _ in $(seq 600); do
  [ -n "$(squeue -h -o %i)" ] || break
  alive || fail "a job failed: $(tail -n 5 "$tmp"/logs/*.out)"
  sleep 1
done
[ -z "$(squeue -h -o %i)" ] || fail "jobs still running after 600 s: $(squeue)"
log "all jobs ended, $((SECONDS - started)) s after submission"
# A job's state and exit code, as slurmctld keeps them for MinJobAge.
state() { scontrol -o show job "$1" | grep -oE 'JobState=[A-Z_]+|ExitCode=[0-9:]+' | tr '\n' ' '; }
[[ $(state "$learner") == "JobState=COMPLETED ExitCode=0:0 " ]] || fail "learner: $(state "$learner")"
[[ $(state "${actors}_1") == "JobState=COMPLETED ExitCode=0:0 " ]] || fail "actor 1: $(state "${actors}_1")"
[[ $(state "${actors}_2") == "JobState=CANCELLED "* ]] || fail "actor 2: $(state "${actors}_2")"
grep -q "the run is over" "$tmp/logs/rzero-actor-${actors}_1.out" || fail "actor 1 did not see the run end"

check_run "$tmp/run" 8 2
checkpoint=$(cat "$tmp/run/latest")
arena_args "$tmp/run/checkpoints/$checkpoint" "$tmp/results.jsonl"
"$bin/arena" "${ARENA_ARGS[@]}" >&2
check_perfect_play "$tmp/results.jsonl"
log "slurm: passed in $SECONDS s"
