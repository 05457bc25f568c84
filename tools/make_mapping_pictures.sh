#!/usr/bin/env bash
# Regenerates docs/images/mapping/*.png (docs/techniques/projection-mappings.md): every
# scenes/mapping_*.json and scenes/distortion_*.json on the GPU path and the CPU reference, a CPU-vs-GPU difference line per picture, and the `moire param stats`
# numbers the section quotes.
# Usage: tools/make_mapping_pictures.sh [path/to/moire]   (default build/release/moire)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
BIN=${1:-build/release/moire}
OUT=docs/images/mapping
mkdir -p "$OUT"
for scene in scenes/mapping_*.json scenes/distortion_*.json; do
  name=$(basename "$scene" .json)
  "$BIN" render "$scene" --backend gpu -o "$OUT/$name.png" >/dev/null
  "$BIN" render "$scene" --backend cpu -o "$OUT/$name-cpu.png" >/dev/null
  printf '%-26s ' "$name"
  { "$BIN" compare "$OUT/$name.png" "$OUT/$name-cpu.png" || true; } | grep -oE "max abs error +[0-9.e-]+ \([0-9.]+ of 255\)|mean abs error +[0-9.e-]+" | tr "\n" " "
  echo
  rm "$OUT/$name-cpu.png"
done
# What the seam handling buys: the same sphere with mapping.glsl's wrapped u difference removed
# (a copy of shaders/ with the period set to 0): the quads across the seam take the LOD of a
# footprint one period wide, a blurred column.
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cp -r shaders "$TMP/"
sed -i 's/const float period = type == .*$/const float period = 0.0;/' "$TMP/shaders/include/mapping.glsl"
grep -q 'const float period = 0.0;' "$TMP/shaders/include/mapping.glsl"
MOIRE_SHADER_DIR="$TMP/shaders" "$BIN" render scenes/mapping_sphere.json --backend gpu \
  -o "$OUT/mapping_sphere-nowrap.png" >/dev/null
# And the box mapping with the quad's plain differences instead of the face's projection.
cp -r shaders "$TMP/cube"
sed -i 's|if (type == MOIRE_MAP_CUBE) {  // the face projection|if (false) {|' "$TMP/cube/include/mapping.glsl"
grep -q 'if (false) {' "$TMP/cube/include/mapping.glsl"
MOIRE_SHADER_DIR="$TMP/cube" "$BIN" render scenes/mapping_cube.json --backend gpu \
  -o "$OUT/mapping_cube-plain.png" >/dev/null
# The per-triangle numbers behind the heat maps (the same param::measure the renderers paint).
"$BIN" param stats scenes/param/sphere.gltf
"$BIN" param stats scenes/param/bumpy_patch.gltf
"$BIN" param stats scenes/mapping_planar/mapping_planar.gltf
"$BIN" param stats scenes/mapping_cylinder/mapping_cylinder.gltf
