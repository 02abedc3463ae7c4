#!/usr/bin/env bash
# The render benchmark: the seed's multiple-objects scene at 1920×1080 with 16 samples
# per pixel, flat (as the book) and matte with a point light and shadows, on 1 and on 2
# threads. Prints, per case, the median of RUNS runs of the in-render time (the time
# raggio reports) and of the whole process, and the rays per second.
#
# Usage: bench/render.sh [RUNS]   (default 5)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-5}
cargo build --release --quiet --manifest-path "$root/Cargo.toml" -p raggio-cli
raggio="$root/target/release/raggio"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

printf '%-22s %7s %10s %10s %10s %12s\n' scene threads render_s process_s Mrays/s rays
for scene in multiple-objects multiple-objects-lit; do
  for threads in 1 2; do
    renders=(); procs=(); line=
    for _ in $(seq "$runs"); do
      start=$(date +%s.%N)
      line=$("$raggio" render "$root/scenes/seed/$scene.toml" -o "$out/$scene.png" \
        --width 1920 --height 1080 --samples 16 --threads "$threads" 2>&1 >/dev/null)
      end=$(date +%s.%N)
      # "… spp, loaded in L s, rendered in R s; …" (older raggio: "… spp, R s; …").
      renders+=("$(grep -oE '(rendered in|spp,) [0-9.]+ s;' <<<"$line" | grep -oE '[0-9.]+' | tail -1)")
      procs+=("$(echo "$end - $start" | bc -l)")
    done
    r=$(printf '%s\n' "${renders[@]}" | median)
    p=$(printf '%s\n' "${procs[@]}" | median)
    rays=$(sed -E 's/.*rays: ([0-9]+) primary, ([0-9]+) shadow.*/\1 \2/' <<<"$line" | awk '{print $1 + $2}')
    printf '%-22s %7s %10.3f %10.3f %10.1f %12s\n' "$scene" "$threads" "$r" "$p" "$(echo "$rays / $r / 1000000" | bc -l)" "$rays"
  done
done
