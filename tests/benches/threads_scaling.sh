#!/usr/bin/env bash
# Parallel scaling of `gearcm generate` and `gearcm features` on work of 8 logs: wall time with
# `--threads 1` beside `--threads 2`, alternating rounds, median per side and their ratio
# (one thread / two threads: 2.0 is perfect scaling).
#
#   tests/benches/threads_scaling.sh [ROUNDS] [LOGS] [DURATION_S]
#
# Builds the release binary of this checkout. The sweep is the healthy seed 000 scenario
# replicated LOGS times (default 8) for DURATION_S seconds (default 10); the feature run reads
# those logs in 1 s windows. Outputs of both sides are checked byte for byte equal.
set -euo pipefail
cd "$(dirname "$0")/../.."
rounds=${1:-3}
logs=${2:-8}
duration=${3:-10}
cargo build --release --locked --quiet
bin=${CARGO_TARGET_DIR:-$PWD/target}/release/gearcm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/sweep.toml" <<TOML
name = "scaling"
base = "$PWD/datasets/scenarios/seed000-healthy.toml"
seed = 1
duration_s = $duration

[grid]
replicates = $logs

[[grid.fault]]
kind = "none"
TOML

# Start and end of a command (s, bash's clock).
wall() { local t0=$EPOCHREALTIME; "$@" >/dev/null 2>&1; echo "$t0 $EPOCHREALTIME"; }

: > "$work/times"
for r in $(seq "$rounds"); do
  for n in 1 2; do
    rm -rf "$work/set-$n"
    echo "generate $n $(wall "$bin" --threads "$n" generate --sweep "$work/sweep.toml" --out "$work/set-$n")" >> "$work/times"
    echo "features $n $(cd "$work/set-$n" && wall "$bin" --threads "$n" features log-*.mcap --out "$work/features-$n.parquet")" >> "$work/times"
  done
  for f in "$work"/set-1/*; do cmp -s "$f" "$work/set-2/$(basename "$f")" || { echo "error: $(basename "$f") differs" >&2; exit 1; }; done
  cmp -s "$work/features-1.parquet" "$work/features-2.parquet" || { echo "error: feature tables differ" >&2; exit 1; }
done
python3 - "$work/times" "$rounds" "$logs" "$duration" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
rounds, logs, duration = sys.argv[2:]
print(f"{logs} logs of {duration} s, {rounds} rounds (median wall time)")
print("| command | 1 thread | 2 threads | ratio |")
print("|---|---|---|---|")
for cmd in ("generate", "features"):
    one = statistics.median(float(b) - float(a) for c, n, a, b in rows if c == cmd and n == "1")
    two = statistics.median(float(b) - float(a) for c, n, a, b in rows if c == cmd and n == "2")
    print(f"| {cmd} | {one:.3f} s | {two:.3f} s | {one / two:.2f} |")
PY
