#!/usr/bin/env bash
# Speed of the conditioned baseline beside today's pooled one, on the same inputs, in the same
# run: `gearcm baseline` and `gearcm compare` on FILES feature tables of WINDOWS windows each
# (one channel, the 24 monitored features, loads spread over 20..100 %), with `--condition none`
# and with `--condition load`, alternating rounds; prints each round's CPU times (user +
# system, from /usr/bin/time) and the median ratio.
#
#   tests/benches/conditioned_baseline_side_by_side.sh path/to/gearcm [FILES] [WINDOWS] [ROUNDS]
#
# Defaults: 1000 files, 60 windows, 3 rounds. The tables are written by python3 (standard
# library only) into a temporary folder that is removed at the end.
set -euo pipefail
bin=$(realpath "${1:?usage: $0 path/to/gearcm [FILES] [WINDOWS] [ROUNDS]}")
files=${2:-1000}
windows=${3:-60}
rounds=${4:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$work" "$files" "$windows" <<'PY'
import math, random, sys
work, files, windows = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
features = ["rms", "kurtosis", "crest_factor", "mesh_amplitude_h1", "mesh_amplitude_h2",
            "mesh_amplitude_h3", "ser_h1", "ser_h2", "ser_h3", "ser_gear_h1", "ser_gear_h2",
            "ser_gear_h3", "fm0", "fm4", "na4", "m6a", "energy_ratio", "envelope_amplitude_o1",
            "fm0_gear", "fm4_gear", "na4_gear", "m6a_gear", "energy_ratio_gear",
            "envelope_amplitude_gear_o1"]
rng = random.Random(1)
for f in range(files):
    load = 20.0 + 80.0 * rng.random()
    with open(f"{work}/t{f:04}.csv", "w") as out:
        out.write("file,channel,unit,window_start_s,load,load_unit,schema_version,shaft_frequency_hz,"
                  + ",".join(features) + "\n")
        for w in range(windows):
            vals = [(1.0 + k / 10.0) * (1.0 + 0.5 * load / 100.0) + rng.gauss(0.0, 0.05)
                    for k in range(len(features))]
            out.write(f"log{f:04}.mcap,a1,g,{w},{load:.3f},%,3,25.0,"
                      + ",".join(f"{v:.6f}" for v in vals) + "\n")
PY
# CPU seconds (user + system) of one command: steadier than wall time on a shared machine.
cpu() {
    /usr/bin/time -f '%U %S' -o "$work/time" "$@" >/dev/null 2>&1
    awk '{print $1 + $2}' "$work/time"
}
run() {
    local b c
    b=$(cpu "$bin" baseline "$work"/t*.csv --condition "$1" --out "$work/b-$1.json")
    c=$(cpu "$bin" compare "$work"/t*.csv --baseline "$work/b-$1.json" --out "$work/f-$1.csv")
    echo "$b $c"
}
ratios=()
for r in $(seq "$rounds"); do
    read -r bn cn < <(run none)
    read -r bl cl < <(run load)
    ratio=$(echo "scale=3; ($bl + $cl) / ($bn + $cn)" | bc)
    ratios+=("$ratio")
    echo "round $r: none baseline ${bn}s compare ${cn}s | load baseline ${bl}s compare ${cl}s | ratio $ratio"
done
printf '%s\n' "${ratios[@]}" | sort -n | awk '{a[NR]=$1} END {print "median ratio (load / none):", a[int((NR+1)/2)]}'
