#!/bin/sh
# Regenerates docs/images/texture/*.png and prints the quality tables
# docs/techniques/texture-filtering.md and docs/techniques/mip-generation.md show:
# every texture filter on both paths and the CPU ground truth on scenes/checker_floor.json, and
# on scenes/mip_filters.json (a 250x250 zone plate: odd mip levels) the mip filters, with the
# picture of the GPU's chains (mip-filters.png: rows blit, compute box, compute Lanczos-3;
# columns levels 1-4, each magnified to level 1's size).
# Usage: tools/make_texture_pictures.sh [path/to/moire]   (default build/release/moire)
# FLIP columns need NVIDIA FLIP (tools/dev setup installs it into .venv/).
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
mkdir -p docs/images/texture docs/images/texture/mip_filters
"$BIN" texture-quality scenes/checker_floor.json --images docs/images/texture
"$BIN" texture-quality scenes/mip_filters.json --images docs/images/texture/mip_filters \
  --mip-picture docs/images/texture/mip-filters.png
# Magnification near the camera (the zone plate's texels are about 6 px wide in the bottom rows):
# point sampling shows blocky texels, bilinear does not. The bottom 64 rows, cropped.
for f in point bilinear; do
  oiiotool docs/images/texture/mip_filters/$f-gpu.png --cut 320x64+0+116 \
    -o docs/images/texture/mip_filters/$f-magnified.png
done
# Only the mip-filter renders of the second scene are shown; keep the folder small.
find docs/images/texture/mip_filters -name '*.png' \
  ! -name 'trilinear-gpu.png' ! -name 'trilinear-compute-box-gpu.png' \
  ! -name 'trilinear-compute-lanczos-gpu.png' ! -name 'ground_truth.png' \
  ! -name 'aniso16-gpu.png' ! -name 'aniso16-cpu.png' ! -name '*-magnified.png' -delete
# The affine-interpolation demo, perspective-correct and affine.
"$BIN" render scenes/affine_quad.json -o docs/images/texture/affine_quad-affine.png >/dev/null
"$BIN" render scenes/affine_quad.json --set render.texture.interpolation=perspective \
  -o docs/images/texture/affine_quad-perspective.png >/dev/null
