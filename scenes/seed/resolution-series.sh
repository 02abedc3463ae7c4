#!/usr/bin/env bash
# Renders the lecture's resolution series (seed §4): the same window at six sizes.
# Usage: scenes/seed/resolution-series.sh [OUT_DIR]   (default: out/resolution)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-out/resolution}
mkdir -p "$out"
raggio=${RAGGIO:-}
if [ -z "$raggio" ]; then
  cargo build --release --quiet --manifest-path "$here/../../Cargo.toml" -p raggio-cli
  raggio="$here/../../target/release/raggio"
fi
for size in 6x4 12x8 24x16 60x40 120x80 150x100; do
  w=${size%x*}; h=${size#*x}
  "$raggio" render "$here/resolution.toml" -o "$out/resolution-$size.png" --width "$w" --height "$h" --quiet
  echo "$out/resolution-$size.png"
done
