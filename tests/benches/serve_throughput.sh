#!/usr/bin/env bash
# Inbox throughput of `gearcm serve` beside batch `gearcm features` on the same logs: LOGS
# healthy logs of DURATION_S seconds of the seed 000 pair (default 16 of 4 s), 1 s windows, 2
# threads each side (`gearcm --threads 2 features`; `gearcm serve --workers 2`). Alternating
# rounds, median wall time per side, and the service's throughput as a fraction of batch
# (batch time / service time; the issue asks for >= 0.8).
#
#   tests/benches/serve_throughput.sh [ROUNDS] [LOGS] [DURATION_S]
#
# The service side is timed from the moment the logs are renamed into its inbox (all at once,
# as a logger's burst; --settle-s 0, --poll-interval-s 0.05) to the moment /api/v1/status
# reports them all analysed, so it includes what batch `features` does not: the comparison
# with the baseline, the flag rows, one pair of Parquet parts and two checkpoint records per
# log. The baseline is built once from two other healthy logs.
#
# Uses $GEARCM_BIN if set, else builds the release binary of this checkout.
set -euo pipefail
cd "$(dirname "$0")/../.."
rounds=${1:-3}
logs=${2:-16}
duration=${3:-4}
if [ -n "${GEARCM_BIN:-}" ]; then
  bin=$GEARCM_BIN
else
  cargo build --release --locked --quiet
  bin=${CARGO_TARGET_DIR:-$PWD/target}/release/gearcm
fi
work=$(mktemp -d)
server=""
cleanup() { [ -n "$server" ] && kill "$server" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
sweep() {
  cat > "$work/$1.toml" <<TOML
name = "$1"
base = "$PWD/datasets/scenarios/seed000-healthy.toml"
seed = $2
duration_s = $duration

[grid]
replicates = $3

[[grid.fault]]
kind = "none"
TOML
  "$bin" generate --sweep "$work/$1.toml" --out "$work/$1" >/dev/null 2>&1
}
sweep logs 1 "$logs"
sweep fleet 900 2
"$bin" features "$work"/fleet/*.mcap --out "$work/fleet.parquet" >/dev/null 2>&1
"$bin" baseline "$work/fleet.parquet" --gear datasets/gears/spur-22-133.toml --out "$work/baseline.json" >/dev/null 2>&1

# Waits (one process, a request every 20 ms) until the service at $1 has analysed $2 inputs.
wait_analysed() {
  python3 - "$1" "$2" <<'PY'
import json, sys, time, urllib.request
while json.load(urllib.request.urlopen(f"http://{sys.argv[1]}/api/v1/status"))["analysed"]["files"] != int(sys.argv[2]):
    time.sleep(0.02)
PY
}

: > "$work/times"
for r in $(seq "$rounds"); do
  rm -f "$work/batch.parquet"
  t0=$EPOCHREALTIME
  "$bin" --threads 2 features "$work"/logs/*.mcap --out "$work/batch.parquet" >/dev/null 2>&1
  echo "batch $t0 $EPOCHREALTIME" >> "$work/times"

  rm -rf "$work/inbox" "$work/lake" "$work/staging"
  mkdir -p "$work/inbox" "$work/staging/gb-1"
  cp "$work"/logs/*.mcap "$work/staging/gb-1/"
  "$bin" serve --inbox "$work/inbox" --lake "$work/lake" --baseline "$work/baseline.json" \
    --listen 127.0.0.1:0 --workers 2 --settle-s 0 --poll-interval-s 0.05 > "$work/serve.out" 2>/dev/null &
  server=$!
  while ! [ -s "$work/serve.out" ]; do sleep 0.05; done
  addr=$(python3 -c 'import json, sys; print(json.loads(open(sys.argv[1]).readline())["listen"])' "$work/serve.out")
  t0=$EPOCHREALTIME
  mv "$work/staging/gb-1" "$work/inbox/gb-1"
  wait_analysed "$addr" "$logs"
  echo "serve $t0 $EPOCHREALTIME" >> "$work/times"
  kill -TERM "$server"; wait "$server" || true; server=""
done
python3 - "$work/times" "$rounds" "$logs" "$duration" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
rounds, logs, duration = sys.argv[2:]
t = {k: statistics.median(float(b) - float(a) for c, a, b in rows if c == k) for k in ("batch", "serve")}
print(f"{logs} logs of {duration} s, 1 s windows, 2 threads, {rounds} rounds (median wall time)")
print("| batch `gearcm features` | `gearcm serve` inbox | service throughput / batch |")
print("|---|---|---|")
print(f"| {t['batch']:.3f} s | {t['serve']:.3f} s | {t['batch'] / t['serve']:.2f} |")
PY
