# shellcheck shell=bash disable=SC2034
# What deploy/test/containers.sh, slurm.sh and sizing.sh share: the binaries, s3s-fs, the test run's
# configuration, waiting on a run and judging it. Sourced, not run.

# The tic-tac-toe preset, 8 iterations of 200 games (it plays perfectly from its 5th),
# evaluated every 4: the run of selfplay/tests/scaleout.rs.
RUN_CONFIG='[game]
name = "tictactoe"
[run]
iterations = 8
[evaluation]
every = 4
'

log() { echo "[$(date -u +%H:%M:%S)] $*" >&2; }
fail() { log "FAIL: $*"; exit 1; }

# The directory holding selfplay and arena: $1, else target/release, built if missing.
binaries() {
  local bin=${1:-target/release}
  if [ ! -x "$bin/selfplay" ] || [ ! -x "$bin/arena" ]; then
    log "building selfplay and arena into target/release"
    cargo build --release --locked -p rzero-selfplay -p rzero-arena --bins >&2
    bin=target/release
  fi
  (cd "$bin" && pwd)
}

# Debian packages, installed if a command is missing: apt_need COMMAND PACKAGE...
apt_need() {
  local cmd=$1
  shift
  command -v "$cmd" >/dev/null 2>&1 && return
  log "installing $*"
  apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >&2
}

# s3s-fs, the S3 server of the scale-out tests.
s3s_fs() {
  if command -v s3s-fs >/dev/null 2>&1; then
    command -v s3s-fs
  elif [ -x "$HOME/.cargo/bin/s3s-fs" ]; then
    echo "$HOME/.cargo/bin/s3s-fs"
  else
    log "installing s3s-fs"
    cargo install s3s-fs --version 0.14.1 --features binary --locked --debug >&2
    echo "$HOME/.cargo/bin/s3s-fs"
  fi
}

# A TCP port free on 127.0.0.1.
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# Starts s3s-fs on 127.0.0.1:$2 over the folder $1 (bucket "rzero"); sets S3_PID.
S3_KEY=rzero-test
S3_SECRET=rzero-test-secret
start_s3() {
  local root=$1 port=$2
  mkdir -p "$root/rzero"
  nice "$(s3s_fs)" --host 127.0.0.1 --port "$port" --access-key "$S3_KEY" \
    --secret-key "$S3_SECRET" "$root" >"$root.log" 2>&1 &
  S3_PID=$!
  for _ in $(seq 100); do
    if (echo >"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then return; fi
    sleep 0.1
  done
  fail "s3s-fs did not start: $(cat "$root.log")"
}

# The iterations the run in folder $1 has checkpointed (0 before it exists).
iterations_done() {
  python3 - "$1/state.json" <<'PY' 2>/dev/null || echo 0
import json, sys
print(json.load(open(sys.argv[1]))["iteration"])
PY
}

# Waits until the run in folder $1 has checkpointed $2 iterations, at most $3 seconds; every
# second runs `$4` (a command that fails when a role died), if given.
wait_for_iteration() {
  local dir=$1 want=$2 limit=$3 alive=${4:-true} start=$SECONDS
  until [ "$(iterations_done "$dir")" -ge "$want" ]; do
    [ $((SECONDS - start)) -lt "$limit" ] || fail "iteration $want not reached in $limit s"
    $alive || fail "a role died before iteration $want"
    sleep 1
  done
  log "iteration $want checkpointed"
}

# Judges the finished run in folder $1 of $2 iterations fed by at most $3 actors: every
# iteration has its metrics record of one iteration's games from actors, none staler than 4;
# no actor chunk was taken in twice; the raw policy of the last evaluation is optimal in more
# than 90% of the positions. As selfplay/tests/scaleout.rs does.
check_run() {
  python3 - "$1" "$2" "$3" <<'PY'
import json, sys, os
run, iterations, actors = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
state = json.load(open(f"{run}/state.json"))
assert state["iteration"] == iterations, f"state: iteration {state['iteration']}"
records = [json.loads(l) for l in open(f"{run}/metrics.jsonl") if l.strip()]
last = {}
for r in records:
    last[r["iteration"]] = r
fed = set()
for i in range(iterations):
    r = last.get(i)
    assert r is not None, f"no metrics for iteration {i}"
    assert 200 <= r["games"] < 225, f"iteration {i}: {r['games']} games"
    assert 1 <= (r.get("actors") or 0) <= actors, f"iteration {i}: actors {r.get('actors')}"
    assert r.get("staleness_max") is not None and r["staleness_max"] <= 4, f"iteration {i}: {r}"
    fed.add(r["actors"])
seen = set()
for i in range(iterations):
    for name in open(f"{run}/replay/chunk-{i:06}.sources").read().split():
        assert name not in seen, f"{name} taken in twice"
        seen.add(name)
solved = [r["solver_optimal_share"] for r in records if r.get("solver_optimal_share") is not None]
assert solved and solved[-1] > 0.9, f"raw policy optimal share {solved}"
print(f"run: {iterations} iterations, {len(seen)} actor chunks taken in once each, "
      f"actors per iteration {sorted(fed)}, raw policy optimal in {solved[-1]:.1%}")
PY
}

# Judges arena's results file $1: the network (player a) drew every game against the solver.
check_perfect_play() {
  python3 - "$1" <<'PY'
import json, sys
games = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
assert len(games) == 20, f"{len(games)} games"
lost = [g for g in games if g["score_a"] != 0.5]
assert not lost, f"{len(lost)} of 20 games not drawn against perfect play"
print("perfect play: 20 of 20 games drawn against the solver")
PY
}

# ARENA_ARGS: the arena arguments of that match, for the checkpoint $1, results to $2.
arena_args() {
  ARENA_ARGS=(--game tictactoe --players "az:$1:sims=400" solver --gauntlet --games 20 --out "$2")
}
