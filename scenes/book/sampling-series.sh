#!/usr/bin/env bash
# Renders the sampling scenes with every sampler and every filter (RTFGU ch. 4–5,
# pbrt-v4 §8.8) and puts each series side by side (montage.py) as in
# docs/images/sampling-patterns.png, sampling-patterns-detail.png and sampling-filters.png.
# Usage: scenes/book/sampling-series.sh [OUT_DIR]   (default: out/sampling)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-out/sampling}
mkdir -p "$out"
raggio=${RAGGIO:-}
if [ -z "$raggio" ]; then
  cargo build --release --quiet --manifest-path "$here/../../Cargo.toml" -p raggio-cli
  raggio="$here/../../target/release/raggio"
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Samplers: one sample per pixel (the pixel centre, whatever the sampler), then 16 of each.
patterns=("$out/patterns-1spp.pfm")
"$raggio" render "$here/sampling-patterns.toml" --samples 1 -o "${patterns[0]}" --quiet
for s in regular random jittered n_rooks multi_jittered hammersley; do
  sed "s/^sampler = .*/sampler = \"$s\"/" "$here/sampling-patterns.toml" >"$tmp/p.toml"
  "$raggio" render "$tmp/p.toml" -o "$out/patterns-$s.pfm" --quiet
  patterns+=("$out/patterns-$s.pfm")
done
printf '%s\n' "${patterns[@]}"

# Filters at 64 samples, each image enlarged 4× without interpolation so pixels show.
filters=()
for f in "box|0.5" "tent|1.0" "gaussian|1.5" "mitchell|2.0"; do
  name=${f%|*}; radius=${f#*|}
  sed -e "s/^filter = .*/filter = \"$name\"/" -e "s/^filter_radius = .*/filter_radius = $radius/" \
    -e '/^filter_[bc] = /d' "$here/sampling-filters.toml" >"$tmp/f.toml"
  "$raggio" render "$tmp/f.toml" -o "$out/filters-$name.pfm" --quiet
  filters+=("$out/filters-$name.pfm")
done
printf '%s\n' "${filters[@]}"

python3 "$here/montage.py" "$out/sampling-patterns.png" 1 across "${patterns[@]}"
# The outer rings, where they are thinner than a pixel, enlarged 3×.
python3 "$here/montage.py" "$out/sampling-patterns-detail.png" 3 across --crop 150,20,44,60 "${patterns[@]}"
python3 "$here/montage.py" "$out/sampling-filters.png" 4 down "${filters[@]}"
echo "$out/sampling-patterns.png"
echo "$out/sampling-patterns-detail.png"
echo "$out/sampling-filters.png"
