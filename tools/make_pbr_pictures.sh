#!/bin/sh
# Regenerates the pictures of docs/techniques/pbr-materials.md from the shipped scene
# scenes/pbr_materials.json (tools/make_scenes.py pbr_scene): render.shading = pbr on the GPU path
# and the CPU reference side by side, and the same scene under render.shading = lambert; the
# normal-mapping pictures from scenes/normal_map.json (GPU, CPU, GPU without normal maps) and, when
# ../shared/assets is there, WaterBottle and SheenChair under venice_sunset with and without
# their normal maps (the models and the map are read from there, never copied into the repo).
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
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$BIN" render scenes/normal_map.json --backend gpu -o "$tmp/nm-gpu.png" >/dev/null
"$BIN" render scenes/normal_map.json --backend cpu -o "$tmp/nm-cpu.png" >/dev/null
"$BIN" render scenes/normal_map.json --backend gpu --set render.normal_maps=false \
  -o "$tmp/nm-off.png" >/dev/null
oiiotool "$tmp/nm-gpu.png" "$tmp/nm-cpu.png" "$tmp/nm-off.png" --mosaic 3x1 \
  -o "$out/normal_map_scene.png"
ASSETS=${MOIRE_ASSETS:-../shared/assets}
if [ -d "$ASSETS/models/WaterBottle" ]; then
  lit="--set render.shading=pbr --set render.environment.lighting.enabled=true"
  lit="$lit --set render.environment.map=$ASSETS/env/polyhaven/venice_sunset_1k.hdr"
  tiles=""
  for model in WaterBottle SheenChair; do
    for on in true false; do
      # shellcheck disable=SC2086
      "$BIN" render "$ASSETS/models/$model/glTF/$model.gltf" --backend gpu $lit \
        --set render.normal_maps=$on --set image.width=256 --set image.height=256 \
        -o "$tmp/$model-$on.png" >/dev/null
      tiles="$tiles $tmp/$model-$on.png"
    done
  done
  # shellcheck disable=SC2086
  oiiotool $tiles --mosaic 4x1 -o "$out/normal_maps.png"
fi
