#!/usr/bin/env bash
# Fills fuzz/corpus/TARGET/ with the seed inputs and fuzz/dict/ with the dictionaries:
# the repository's scenes and mesh files, tests/corpus/, icospheres written by the
# `write_icosphere` example, and the small files make_seeds.py generates. Idempotent:
# existing corpus entries (the fuzzer's finds) are kept. Nothing here is committed.
#
#   fuzz/seed.sh
set -euo pipefail
fuzz=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$fuzz")
corpus=$fuzz/corpus
mkdir -p "$corpus"/{scene_toml,scene_json,scene_nff,mesh_ply,mesh_obj,texture_png,texture_exr}

copy() { # copy DEST FILE...: each file under a name unique across folders
    local dest=$1 f
    shift
    for f in "$@"; do
        cp "$f" "$corpus/$dest/$(echo "${f#"$repo"/}" | tr / _)"
    done
}

shopt -s globstar nullglob
copy scene_toml "$repo"/scenes/**/*.toml "$repo"/tests/corpus/bad/*.toml
copy scene_json "$repo"/tests/corpus/bad/*.json
copy scene_nff "$repo"/scenes/**/*.nff "$repo"/tests/corpus/bad/*.nff
copy mesh_ply "$repo"/scenes/**/*.ply "$repo"/tests/corpus/mesh-data/*.ply
copy texture_png "$repo"/scenes/**/*.png

# OBJ inputs are the OBJ, the separator of fuzz/src/harness.rs, then the MTL; the
# harness writes the MTL as m.mtl, so `mtllib` names that.
for obj in "$repo"/scenes/**/*.obj; do
    mtl=${obj%.obj}.mtl
    out=$corpus/mesh_obj/$(basename "$obj")
    sed 's/^mtllib .*/mtllib m.mtl/' "$obj" > "$out"
    if [ -f "$mtl" ]; then
        printf '\n#--- m.mtl ---\n' >> "$out"
        cat "$mtl" >> "$out"
    fi
done

# Icospheres of levels 0–2 (20–320 triangles), binary PLY as the benchmark's mesh.
if [ ! -f "$corpus/mesh_ply/icosphere-2.ply" ]; then
    (cd "$repo" && cargo build -q -p raggio --example write_icosphere)
    for level in 0 1 2; do
        "$repo"/target/debug/examples/write_icosphere "$corpus/mesh_ply/icosphere-$level.ply" $level > /dev/null
    done
fi

python3 "$fuzz"/make_seeds.py "$repo" "$corpus" "$fuzz"/dict
for t in "$corpus"/*/; do
    echo "seed: $(basename "$t"): $(ls "$t" | wc -l) files"
done
