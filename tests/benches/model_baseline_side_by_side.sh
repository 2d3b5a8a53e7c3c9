#!/usr/bin/env bash
# Side-by-side timings of the model-based baseline (`gearcm baseline --model`, 8 runs of 2 s of
# the seed 000 pair at 50 kHz) of this build and another gearcm binary, rounds alternated so
# that a shared machine's drift hits both alike; each round also checks that both wrote the
# same baseline, byte for byte.
#
#   tests/benches/model_baseline_side_by_side.sh OTHER_GEARCM [ROUNDS]
#
# Prints, per round and binary, the wall time and the task-clock (CPU time over all threads)
# in ms, then the median wall-time ratio this build / OTHER_GEARCM.
set -euo pipefail
cd "$(dirname "$0")/../.."
other=${1:?usage: $0 OTHER_GEARCM [ROUNDS]}
rounds=${2:-5}
cargo build --release --quiet
this=target/release/gearcm
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() { # binary, output file -> "wall_ms task_clock_ms"
  local start end clock
  start=$(date +%s%N)
  clock=$(perf stat -x, -e task-clock "$1" baseline --model \
    --scenario datasets/scenarios/seed000-healthy.toml --out "$2" 2>&1 >/dev/null |
    grep task-clock | cut -d, -f1)
  end=$(date +%s%N)
  echo "$(( (end - start) / 1000000 )) ${clock%.*}"
}
ratios=()
for r in $(seq "$rounds"); do
  echo "== round $r $(date +%T), load $(cut -d' ' -f1 /proc/loadavg)"
  read -r new_wall new_clock < <(run "$this" "$out/new.json")
  read -r old_wall old_clock < <(run "$other" "$out/old.json")
  echo "$this wall ${new_wall} ms task-clock ${new_clock} ms"
  echo "$other wall ${old_wall} ms task-clock ${old_clock} ms"
  cmp -s "$out/new.json" "$out/old.json" && echo "baselines identical" || echo "BASELINES DIFFER"
  ratios+=("$(awk -v a="$new_wall" -v b="$old_wall" 'BEGIN { printf "%.3f", a / b }')")
done
printf '%s\n' "${ratios[@]}" | sort -n | awk '{ v[NR] = $1 } END { print "median wall-time ratio (this / other):", v[int((NR + 1) / 2)] }'
