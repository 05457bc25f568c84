#!/usr/bin/env bash
# Regenerates the environment-map pictures in docs/images/ (docs/techniques/environment-maps.md):
# one Poly Haven lat-long HDR (from ../shared/assets) converted by `moire envmap convert` to every
# map type, written as PNG (sRGB 8-bit, values above 1 clipped).
# Usage: tools/make_envmap_pictures.sh [build dir, default build/release]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin="${1:-build/release}/moire"
[[ -x "$bin" ]] || { echo "build first: tools/dev setup" >&2; exit 2; }
src="${MOIRE_ASSETS:-../shared/assets}/env/polyhaven/venice_sunset_1k.hdr"
[[ -f "$src" ]] || { echo "missing $src (set MOIRE_ASSETS)" >&2; exit 2; }
mkdir -p docs/images
"$bin" envmap convert "$src" --to latlong --size 128 -o docs/images/envmap-latlong.png
"$bin" envmap convert "$src" --to sphere --size 256 -o docs/images/envmap-sphere.png
"$bin" envmap convert "$src" --to cube --size 64 -o docs/images/envmap-cube-cross.png
"$bin" envmap convert "$src" --to paraboloid --size 128 -o docs/images/envmap-paraboloid.png
# Environment mapping in scene renders (docs/techniques/environment-maps.md, "Pictures"): each
# shipped procedural map itself (scenes/envmap/, made by tools/make_scenes.py) and the reflective sphere
# of scenes/envmap_<type>.json using it, with the map as the background; the cube map also
# through the manual face lookup, and the roughness row (scenes/envmap_rough.json). GPU path.
mkdir -p docs/images/envmap
for t in latlong sphere paraboloid; do
  cp "scenes/envmap/env_$t.png" "docs/images/envmap/map-$t.png"
done
cp scenes/envmap/env_cube_cross.png docs/images/envmap/map-cube.png
for s in latlong sphere cube cube_faces paraboloid rough; do
  "$bin" render "scenes/envmap_$s.json" -o "docs/images/envmap/render-$s.png"
done
# The same scene on the CPU reference, for the eye (the parity numbers are the tests').
"$bin" render scenes/envmap_cube.json --backend cpu -o docs/images/envmap/render-cube-cpu.png
