#!/usr/bin/env bash
# Side-by-side timings of this checkout's criterion benchmarks (stiffness, dynamics, features)
# against another commit's, on one core, in the same run. (`gearcm baseline --model` has its own
# script, model_baseline_side_by_side.sh.)
#
#   tests/benches/side_by_side.sh REF_REV [ROUNDS]
#   REF_DIR=CHECKOUT_OF_REF_REV MEASUREMENT_S=3 tests/benches/side_by_side.sh REF_REV [ROUNDS]
#
# REF_REV (a commit, e.g. the one before a refactor) is checked out in a temporary worktree and
# built into the same target directory, so the dependencies compile once. Each round runs every
# benchmark of REF_REV and then of this checkout, alternating
# so that the drift of a shared machine hits both alike. The summary gives, per benchmark, the
# median over the rounds of criterion's point estimate for each side and their ratio
# (this checkout / REF_REV: below 1 is faster).
set -euo pipefail
cd "$(dirname "$0")/../.."
ref=${1:?usage: side_by_side.sh REF_REV [ROUNDS]}
rounds=${2:-3}
target=${CARGO_TARGET_DIR:-$PWD/target}
export CARGO_TARGET_DIR=$target

work=$(mktemp -d)
# REF_DIR: an existing checkout of REF_REV to build instead of a temporary worktree (its build
# stays fresh between calls, since the crate's path is part of cargo's fingerprint).
ref_dir=${REF_DIR:-$work/ref}
cleanup() {
  [ -n "${REF_DIR:-}" ] || git worktree remove --force "$work/ref" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
[ -n "${REF_DIR:-}" ] || git worktree add --quiet --detach "$work/ref" "$ref"

# Builds the bench executables of one checkout, copies them aside and prints their names.
build() {
  local dir=$1 side=$2
  (cd "$dir" && cargo bench --locked --no-run --message-format=json 2>/dev/null) |
    python3 -c '
import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and "bench" in m["target"]["kind"]:
        print(m["target"]["name"], m["executable"])
' | while read -r name exe; do cp "$exe" "$work/bench-$side-$name"; echo "$name"; done
}
echo "== building $ref"
build "$ref_dir" ref >/dev/null
echo "== building this checkout ($(git rev-parse --short HEAD))"
benches=$(build "$PWD" head)

# Criterion prints "NAME  time: [lo mid hi]" (a long NAME on the line before). One line a
# benchmark: "side<TAB>name<TAB>seconds".
parse() {
  local side=$1
  awk -v side="$side" '
    function secs(v, u) { return v * (u == "ns" ? 1e-9 : u == "µs" || u == "us" ? 1e-6 : u == "ms" ? 1e-3 : 1) }
    # Only a duration counts: the "time: [+1.2% ...]" line after it is a change in percent.
    /time:/ {
      line = $0; sub(/^[ \t]+/, "", line)
      i = index(line, "time:")
      name = substr(line, 1, i - 1); sub(/[ \t]+$/, "", name)
      if (name == "") name = prev
      rest = substr(line, i + 5); gsub(/[\[\]]/, "", rest); split(rest, f, " ")
      if (f[4] ~ /^(ns|µs|us|ms|s)$/) printf "%s\t%s\t%.9g\n", side, name, secs(f[3], f[4])
    }
    { t = $0; sub(/^[ \t]+/, "", t); sub(/[ \t]+$/, "", t); if (t != "" && t !~ /time:|thrpt:|change:|Found|outlier|Benchmarking|Warning|mild|severe|Performance|No change|Change within|improved|regressed/) prev = t }
  '
}

results=$work/results.tsv
: >"$results"
for r in $(seq "$rounds"); do
  echo "== round $r of $rounds, $(date +%T), load $(cut -d' ' -f1 /proc/loadavg)"
  for side in ref head; do
    for b in $benches; do
      taskset -c 0 "$work/bench-$side-$b" --bench --warm-up-time 1 --measurement-time "${MEASUREMENT_S:-3}" --noplot --discard-baseline \
        2>/dev/null | parse "$side" >>"$results"
    done
  done
done

python3 - "$results" "$ref" <<'PY'
import statistics, sys
from collections import defaultdict
rows = defaultdict(lambda: defaultdict(list))
for line in open(sys.argv[1], encoding="utf-8"):
    side, name, secs = line.rstrip("\n").split("\t")
    rows[name][side].append(float(secs))
def fmt(s):
    return f"{s*1e3:.3f} ms" if s < 1 else f"{s:.3f} s"
print(f"\n| benchmark | {sys.argv[2]} | this checkout | ratio |\n|---|---|---|---|")
for name, sides in rows.items():
    if "ref" in sides and "head" in sides:
        a, b = statistics.median(sides["ref"]), statistics.median(sides["head"])
        print(f"| {name} | {fmt(a)} | {fmt(b)} | {b/a:.3f} |")
PY
