#!/bin/sh
# Regenerates the pictures of docs/techniques/pbr-materials.md from the shipped scene
# scenes/pbr_materials.json (tools/make_scenes.py pbr_scene): render.shading = pbr on the GPU path
# and the CPU reference side by side, and the same scene under render.shading = lambert.
# Usage: tools/make_pbr_pictures.sh [path/to/moire]   (default build/release/moire)
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
[ -x "$BIN" ] || { echo "build first: cmake --build build/release --target moire" >&2; exit 2; }
out=docs/images/pbr
mkdir -p "$out"
"$BIN" render scenes/pbr_materials.json --backend gpu -o "$out/pbr_materials-gpu.png" >/dev/null
"$BIN" render scenes/pbr_materials.json --backend cpu -o "$out/pbr_materials-cpu.png" >/dev/null
oiiotool "$out/pbr_materials-gpu.png" "$out/pbr_materials-cpu.png" --mosaic 2x1 \
  -o "$out/pbr_materials-pair.png"
rm "$out/pbr_materials-gpu.png" "$out/pbr_materials-cpu.png"
"$BIN" render scenes/pbr_materials.json --backend gpu --set render.shading=lambert \
  -o "$out/pbr_materials-lambert.png" >/dev/null
