#!/usr/bin/env bash
# Regenerates docs/images/param/*.png (docs/techniques/parameterizations.md): distortion
# heat maps in texture space (`moire param stats --heatmap`) of the procedural meshes of
# tools/make_param_meshes.py and of ToyCar's "Fabric" primitive (../shared/assets), before and
# after `moire param solve`, the solved meshes rendered with a checker (`--checker`), and prints
# the before/after numbers the section quotes.
# Usage: tools/make_param_pictures.sh [path/to/moire]   (default build/release/moire)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
BIN=${1:-build/release/moire}
OUT=docs/images/param
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
heat() { "$BIN" param stats "$@" --heatmap-size 192 >/dev/null; }
heat scenes/param/sphere.gltf --heatmap "$OUT/sphere-latlong-angle.png"
heat scenes/param/sphere.gltf --metric area --heatmap "$OUT/sphere-latlong-area.png"
heat scenes/param/bumpy_patch.gltf --heatmap "$OUT/bump-planar-angle.png"
heat scenes/param/hemisphere.gltf --heatmap "$OUT/hemisphere-spherical-angle.png"
toycar=../shared/assets/models/ToyCar/glTF/ToyCar.gltf
for m in tutte harmonic lscm; do
  "$BIN" param solve scenes/param/hemisphere.gltf --method $m -o "$TMP/hemisphere-$m.gltf"
  heat "$TMP/hemisphere-$m.gltf" --heatmap "$OUT/hemisphere-$m-angle.png"
  "$BIN" param solve scenes/param/bumpy_patch.gltf --method $m -o "$TMP/bump-$m.gltf"
  heat "$TMP/bump-$m.gltf" --heatmap "$OUT/bump-$m-angle.png"
  if [[ -f "$toycar" ]]; then
    "$BIN" param solve "$toycar" --mesh 1 --method $m -o "$TMP/toycar-$m.gltf"
    heat "$TMP/toycar-$m.gltf" --heatmap "$OUT/toycar-fabric-$m-angle.png"
  fi
done
# The solved meshes with a checker texture, rendered by the CPU reference (squares stay squares
# where the map is conformal).
render() { "$BIN" render "$@" --backend cpu --size 256x256 >/dev/null; }
for m in tutte harmonic lscm; do
  "$BIN" param solve scenes/param/hemisphere.gltf --method $m --checker 16 \
    -o "$TMP/hemi-$m.gltf" >/dev/null
  render "$TMP/hemi-$m.gltf" --set camera.position=0,0,3 -o "$OUT/hemisphere-$m-checker.png"
  "$BIN" param solve scenes/param/bumpy_patch.gltf --method $m --checker 12 \
    -o "$TMP/bumpc-$m.gltf" >/dev/null
  render "$TMP/bumpc-$m.gltf" --set camera.position=0,-2.2,1.8 --set camera.up=0,0,1 \
    -o "$OUT/bump-$m-checker.png"
  if [[ -f "$toycar" ]]; then
    "$BIN" param solve "$toycar" --mesh 1 --method $m --checker 24 \
      -o "$TMP/toyc-$m.gltf" >/dev/null
    render "$TMP/toyc-$m.gltf" -o "$OUT/toycar-fabric-$m-checker.png"
  fi
done
if [[ -f "$toycar" ]]; then
  heat "$toycar" --mesh 1 --heatmap "$OUT/toycar-fabric-original-angle.png"
fi
echo "$OUT"
