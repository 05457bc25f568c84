#!/bin/sh
# Regenerates the special-texture-map pictures of docs/techniques/special-maps.md from
# the shipped scenes (tools/make_scenes.py special_scenes): 1D textures (isophotes, toon ramp, contour lines), the 3D wood volume, pre- vs post-classification; GPU path and CPU
# reference side by side for each.
# Usage: tools/make_special_pictures.sh [path/to/moire]   (default build/release/moire)
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
[ -x "$BIN" ] || { echo "build first: cmake --build build/release --target moire" >&2; exit 2; }
mkdir -p docs/images/special
for s in special_1d special_wood special_classification; do
  "$BIN" render "scenes/$s.json" --backend gpu -o "docs/images/special/$s-gpu.png" >/dev/null
  "$BIN" render "scenes/$s.json" --backend cpu -o "docs/images/special/$s-cpu.png" >/dev/null
done
# The classification pair magnified 2x around the left hill's top: the thin isolines of
# post-classification against the smeared vertex colours of pre-classification.
oiiotool docs/images/special/special_classification-gpu.png --cut 480x110+0+40 \
  --resize:filter=box 960x220 -o docs/images/special/special_classification-zoom.png
