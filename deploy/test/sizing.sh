#!/usr/bin/env bash
# How many actors one learner takes in, measured: for N = 1.. actor processes (one thread
# each) and one learner, a run of GAME's preset for ITERATIONS iterations in a folder store on
# this machine; per N, the games a second taken in, the learner's busy share (training over
# iteration time; the rest it waits for games), the staleness of what it trained on, the chunks
# skipped as too stale, and the learner's training rate (new samples per second of training).
# The first row is the single-process run of the same configuration, which plays and trains in
# turn on every core: its training rate is that of a learner with the machine to itself.
#
#   deploy/test/sizing.sh [BIN_DIR] [GAME] [ITERATIONS] [N...]   (default: target/release
#                                                                 tictactoe 8 1 2 3 4)
# Prints a Markdown table. The machine's other load skews the figures: rerun on a quiet one.
set -euo pipefail
cd "$(dirname "$0")/../.."
. deploy/test/lib.sh
bin=$(binaries "${1:-}")
game=${2:-tictactoe}
iterations=${3:-8}
shift $(($# < 3 ? $# : 3))
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(1 2 3 4)
tmp=$(mktemp -d)
pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# One row of the table: the run in folder $1 with $2 actors, started at $3 (epoch seconds).
summary() {
  local wall load
  wall=$(python3 -c "import time; print(time.time() - $3)")
  load=$(cut -d' ' -f1 /proc/loadavg)
  python3 - "$1" "$2" "$wall" "$load" "$tmp" <<'PY'
import json, sys, glob, re
run, n, wall, load, tmp = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4], sys.argv[5]
last = {}
for line in open(f"{run}/metrics.jsonl"):
    if line.strip():
        r = json.loads(line)
        last[r["iteration"]] = r
rs = list(last.values())
games = sum(r["games"] for r in rs)
samples = sum(r["samples"] for r in rs)
train = sum(r["train_seconds"] or 0 for r in rs)
total = sum(r["iteration_seconds"] for r in rs)
stale = [r["staleness_mean"] for r in rs if r.get("staleness_mean") is not None]
stale = f"{sum(stale) / len(stale):.2f} ({max(r.get('staleness_max') or 0 for r in rs)})" if stale else "-"
skipped = sum(r.get("chunks_skipped") or 0 for r in rs)
played = 0
for log in glob.glob(f"{tmp}/actor-{n}-*.log"):
    played += sum(int(m) for m in re.findall(r": (\d+) games, ", open(log).read()))
wasted = f"{1 - games / played:.0%}" if played else "-"
rate = f"{samples / train:.0f}" if train else "-"
print(f"| {n} | {wall:.1f} | {games / wall:.1f} | {samples / wall:.0f} | {train / total:.0%} | "
      f"{stale} | {skipped} | {wasted} | {rate} | {load} |")
PY
}
printf '[game]\nname = "%s"\n[run]\niterations = %s\n[evaluation]\nevery = 1000\n' \
  "$game" "$iterations" >"$tmp/config.toml"
echo "| actors | wall s | games/s taken in | samples/s taken in | learner busy | staleness mean (max) | chunks skipped | actor games wasted | learner trains new samples/s | load |"
echo "|---|---|---|---|---|---|---|---|---|---|"
# The single process first: it plays and trains in turn, on every core, so its training rate is
# what a learner with these cores to itself takes in.
start=$(date +%s.%N)
"$bin/selfplay" --out "$tmp/single" --config "$tmp/config.toml" 2>"$tmp/single.log" ||
  fail "the single process failed: $(tail -5 "$tmp/single.log")"
summary "$tmp/single" single "$start"
for n in "${counts[@]}"; do
  run=$tmp/run-$n
  pids=()
  start=$(date +%s.%N)
  "$bin/selfplay" learner --run "$run" --config "$tmp/config.toml" --work "$tmp/work-$n" \
    --lease-seconds 4 2>"$tmp/learner-$n.log" &
  learner=$!
  pids+=("$learner")
  for i in $(seq "$n"); do
    "$bin/selfplay" actor --run "$run" --id "a$i" --threads 1 --cache "$tmp/cache-$n-$i" \
      2>"$tmp/actor-$n-$i.log" &
    pids+=($!)
  done
  timeout 3600 tail --pid="$learner" -f /dev/null
  wait "$learner" || fail "the learner failed: $(tail -5 "$tmp/learner-$n.log")"
  for pid in "${pids[@]:1}"; do wait "$pid" || true; done
  summary "$run" "$n" "$start"
done
