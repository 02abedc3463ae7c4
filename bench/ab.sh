#!/usr/bin/env bash
# A/B timing of two raggio binaries on the seed's scenes, the way bench/render.sh times
# one: multiple-objects (flat) and multiple-objects-lit at 1920×1080, 16 spp, on 1 and 2
# threads, the two binaries alternating run by run so that a busy machine slows both
# alike. Prints medians of the in-render time and of the process's user+sys CPU time,
# and B/A ratios (below 1: B is faster).
#
# Usage: bench/ab.sh RUNS BIN_A BIN_B
#   e.g. git worktree add /tmp/old 9244bf2 && (cd /tmp/old && cargo build --release -p raggio-cli)
#        bench/ab.sh 5 /tmp/old/target/release/raggio target/release/raggio
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=$1; A=$2; B=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
med() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
for scene in multiple-objects multiple-objects-lit; do
  for th in 1 2; do
    r_A=(); c_A=(); r_B=(); c_B=()
    for _ in $(seq "$runs"); do
      for bin in A B; do
        line=$( { /usr/bin/time -f "CPU %U %S" "${!bin}" render "$root/scenes/seed/$scene.toml" \
          -o "$out/$scene.png" --width 1920 --height 1080 --samples 16 --threads "$th"; } 2>&1 )
        r=$(grep -oE '(rendered in|spp,) [0-9.]+ s;' <<<"$line" | grep -oE '[0-9.]+' | tail -1)
        c=$(grep CPU <<<"$line" | awk '{print $2 + $3}')
        eval "r_$bin+=($r); c_$bin+=($c)"
      done
    done
    ra=$(printf '%s\n' "${r_A[@]}" | med); rb=$(printf '%s\n' "${r_B[@]}" | med)
    ca=$(printf '%s\n' "${c_A[@]}" | med); cb=$(printf '%s\n' "${c_B[@]}" | med)
    printf '%-22s threads %s  render A %.3f B %.3f (B/A %.3f)   cpu A %.2f B %.2f (B/A %.3f)\n' \
      "$scene" "$th" "$ra" "$rb" "$(echo "$rb/$ra" | bc -l)" "$ca" "$cb" "$(echo "$cb/$ca" | bc -l)"
  done
done
