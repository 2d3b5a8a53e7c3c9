#!/usr/bin/env bash
# Side-by-side timings of 10 s of the seed 000 pair at 50 kHz on one core (README, "Dynamics and
# simulate"): rounds of the dynamics benchmark, the scipy reference on the same equations and
# `gearcm simulate`, alternated so that a shared machine's drift hits all of them alike.
#
#   tests/benches/dynamics_side_by_side.sh [ROUNDS] [PYTHON] [OTHER_GEARCM]
#
# ROUNDS defaults to 3, PYTHON to .venv/bin/python (numpy and scipy, as .ci/run installs them);
# OTHER_GEARCM, if given, is a second gearcm binary timed beside this build's.
set -euo pipefail
cd "$(dirname "$0")/../.."
rounds=${1:-3}
python=${2:-.venv/bin/python}
other=${3:-}
cargo build --release --quiet
bench=$(cargo bench --bench dynamics --no-run 2>&1 | sed -n 's/.*Executable .*(\(.*\))/\1/p')
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for r in $(seq "$rounds"); do
  echo "== round $r $(date +%T), load $(cut -d' ' -f1 /proc/loadavg)"
  taskset -c 0 "$bench" --bench --warm-up-time 1 --measurement-time 3 --noplot \
    "seed000_mesh_table|simulator_default|simulator_average" 2>&1 |
    grep -E "^seed|time:" | grep -v "%"
  echo "-- scipy solve_ivp, 0.5 s of signal"
  taskset -c 0 "$python" tests/python/dynamics_reference.py bench --duration-s 0.5 |
    grep -E "wall_time|realtime"
  echo "-- gearcm simulate, 10 s, task-clock (ms)"
  for b in target/release/gearcm $other; do
    t=$(perf stat -x, -e task-clock taskset -c 0 "$b" simulate \
      --scenario datasets/scenarios/seed000-healthy.toml --duration-s 10 --out "$out/run.mcap" \
      2>&1 >/dev/null | grep task-clock | cut -d, -f1)
    echo "$b $t"
  done
done
