#!/usr/bin/env bash
# The standard raggio-vs-Mitsuba comparisons: the flat multiple-objects scene and its
# lit, ambient-free variant, at 200×200 and 1920×1080, 16 spp, RUNS timed runs each
# (default 5, alternating the renderers). Figures go to bench/out/results/*.json, the
# printed reports to bench/out/results/*.txt, difference images beside them.
#
#   bash bench/setup.sh && cargo build --release -p raggio-cli && bash bench/mitsuba/run.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
runs="${RUNS:-5}"
out=bench/out/results
mkdir -p "$out"
py=bench/.venv/bin/python
[ -x "$py" ] || { echo "run.sh: no bench/.venv: run bash bench/setup.sh first" >&2; exit 1; }
for size in 200x200 1920x1080; do
    w="${size%x*}" h="${size#*x}"
    for scene in multiple-objects multiple-objects-direct; do
        name="$scene-$size"
        echo "== $name" >&2
        "$py" bench/mitsuba/compare.py "scenes/seed/$scene.toml" --spp 16 \
            --width "$w" --height "$h" --runs "$runs" --wait-idle "${WAIT_IDLE:-300}" \
            --diff "$out/$name-diff.png" --json "$out/$name.json" 2>&1 | tee "$out/$name.txt"
    done
done
