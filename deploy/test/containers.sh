#!/usr/bin/env bash
# The image run for real: s3s-fs on 127.0.0.1, a learner container and two actor containers
# (podman) on a tic-tac-toe run up to perfect play. Mid-run the liveness probes of deploy/k8s
# run in the learner's and an actor's container; one actor container is stopped (SIGTERM, which
# must stop it at once) and another started; the learner container is killed and a new one
# started, which resumes the run. Exits 0 only if all that held, the run finished with nothing
# lost or doubled, and its final network, judged by `arena` in the image, draws every game
# against perfect play.
#
#   deploy/test/containers.sh [BIN_DIR]   (from the repository root, as root; BIN_DIR holds a
#                                          host build of selfplay, arena and play: target/release)
#
# Installs podman, runc and mmdebstrap (Debian's) and s3s-fs (cargo) if missing, and builds the
# image with deploy/image.sh. Removes its containers, server and files when it ends.
set -euo pipefail
cd "$(dirname "$0")/../.."
. deploy/test/lib.sh

apt_need podman podman
apt_need runc runc
apt_need mmdebstrap mmdebstrap
bin=$(binaries "${1:-}")
s3s_fs >/dev/null
flags=${PODMAN_FLAGS---runtime runc --ulimit nofile=1024:1024 --ulimit nproc=1000:1000}
image=${RZERO_IMAGE:-rzero:0.1.0}
deploy/image.sh "$bin" >&2
# shellcheck disable=SC2086
uid=$(podman run $flags --network none --rm --entrypoint id "$image" -u)
[ "$uid" = 10001 ] || fail "the image runs as uid $uid"

tmp=$(mktemp -d)
tag=rzero-test-$$
cleanup() {
  for c in $(podman ps -a --filter "label=$tag" --format '{{.Names}}'); do
    podman rm -f -t 0 "$c" >/dev/null 2>&1 || true
  done
  [ -z "${S3_PID:-}" ] || kill "$S3_PID" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

port=$(free_port)
start_s3 "$tmp/s3" "$port"
run_dir=$tmp/s3/rzero/ttt
printf '%s' "$RUN_CONFIG" >"$tmp/config.toml"
chmod 644 "$tmp/config.toml"

# A container of the image on the host's network (s3s-fs listens on 127.0.0.1 only).
role() {
  local name=$1
  shift
  # shellcheck disable=SC2086
  podman run -d $flags --name "$tag-$name" --label "$tag" --network host \
    -e AWS_ENDPOINT="http://127.0.0.1:$port" -e AWS_ALLOW_HTTP=true \
    -e AWS_ACCESS_KEY_ID="$S3_KEY" -e AWS_SECRET_ACCESS_KEY="$S3_SECRET" -e AWS_REGION=us-east-1 \
    -e RZERO_HEARTBEAT=/tmp/heartbeat \
    -v "$tmp/config.toml:/etc/rzero/config.toml:ro" "$image" "$@" >/dev/null
  log "started container $name: $*"
}
learner() {
  role "$1" learner --run s3://rzero/ttt --config /etc/rzero/config.toml --lease-seconds 4
}
actor() {
  role "$1" actor --run s3://rzero/ttt --id "$1" --games 25 --threads 1
}
# Fails once a container of the run has exited with a failure.
alive() {
  local c code
  for c in $(podman ps -a --filter "label=$tag" --filter status=exited --format '{{.Names}}'); do
    code=$(podman inspect --format '{{.State.ExitCode}}' "$c")
    # 0: done; 137: killed by the test; 143: stopped by the test (SIGTERM)
    if [ "$code" != 0 ] && [ "$code" != 137 ] && [ "$code" != 143 ]; then
      podman logs "$c" 2>&1 | tail -20 >&2
      return 1
    fi
  done
}
# Waits for container $1 to exit; fails unless it exited 0.
finished() {
  local code
  # In the background, so that an interrupt is handled at once (bash defers its traps while
  # a foreground command runs).
  timeout 600 podman wait "$tag-$1" >"$tmp/$1.exit" &
  wait $! || fail "$1 did not finish"
  code=$(cat "$tmp/$1.exit")
  [ "$code" = 0 ] || { podman logs "$tag-$1" 2>&1 | tail -20 >&2; fail "$1 exited $code"; }
  log "$1 finished"
}

started=$SECONDS
learner learner
actor a
actor b
wait_for_iteration "$run_dir" 2 600 alive
# The liveness probes of deploy/k8s, run in the containers (judged at the end).
probes=ok
for c in learner a; do
  podman exec "$tag-$c" sh -c 'find /tmp/heartbeat -mmin -2 | grep -q .' || probes="$probes, not $c"
done
log "liveness probes: $probes"
# SIGTERM, as `kubectl delete pod` sends: tini passes it on and the actor stops at once
# (without tini, PID 1 would ignore it and podman kill it after 30 s).
stop_started=$SECONDS
podman stop -t 30 "$tag-b" >/dev/null
[ $((SECONDS - stop_started)) -lt 10 ] || fail "actor b took $((SECONDS - stop_started)) s to stop"
log "stopped actor b with SIGTERM in $((SECONDS - stop_started)) s"
actor c
wait_for_iteration "$run_dir" 3 600 alive
sleep 0.3
podman kill "$tag-learner" >/dev/null
log "killed the learner (SIGKILL)"
sleep 5 # its lease (4 s) expires: a learner started before then is refused, in one line
learner learner2
finished learner2
finished a
finished c
for c in learner learner2 a c; do
  podman logs "$tag-$c" >"$tmp/$c.log" 2>&1
done
grep -q resuming "$tmp/learner2.log" || fail "the new learner did not resume"
grep -q "the run is over" "$tmp/a.log" || fail "actor a did not see the run end"
! grep -E "bad replay chunk|is for" "$tmp"/learner*.log || fail "a chunk was damaged or foreign"
[ ! -e "$run_dir/lease.json" ] || fail "the lease was not given up"
log "run finished in $((SECONDS - started)) s"

check_run "$run_dir" 8 3
checkpoint=$(cat "$run_dir/latest")
# The judge: arena in the image, the run read-only.
mkdir -m 777 "$tmp/judge"
arena_args "/data/checkpoints/$checkpoint" /out/results.jsonl
# shellcheck disable=SC2086
podman run $flags --rm --label "$tag" --network none -v "$run_dir:/data:ro" -v "$tmp/judge:/out" \
  --entrypoint arena "$image" "${ARENA_ARGS[@]}" >&2
check_perfect_play "$tmp/judge/results.jsonl"
[ "$probes" = ok ] || fail "liveness probe: $probes (no heartbeat file)"
log "containers: passed in $SECONDS s"
