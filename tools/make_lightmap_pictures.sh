#!/usr/bin/env bash
# Regenerates the light-map pictures in docs/images/ (docs/techniques/light-maps.md): the
# shipped scene lit dynamically (light maps off), with its baked ambient-occlusion light maps
# (mode multiply) on both paths, the light maps alone on the surfaces (mode only), the irradiance
# light maps in their environment, and the light-map images themselves (oiiotool, from OpenImageIO's tools, linear -> sRGB).
# Usage: tools/make_lightmap_pictures.sh [build dir, default build/release]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin="${1:-build/release}/moire"
[[ -x "$bin" ]] || { echo "build first: tools/dev setup" >&2; exit 2; }
command -v oiiotool >/dev/null || { echo "oiiotool missing (apt install openimageio-tools)" >&2; exit 2; }
mkdir -p docs/images
"$bin" render scenes/lightmap_off.json -o docs/images/lightmap-off.png
"$bin" render scenes/lightmap.json -o docs/images/lightmap-on-gpu.png
"$bin" render scenes/lightmap.json --backend cpu -o docs/images/lightmap-on-cpu.png
"$bin" render scenes/lightmap_only.json -o docs/images/lightmap-only.png
"$bin" render scenes/lightmap_env.json -o docs/images/lightmap-env.png
for m in floor_ao boxes_ao floor_env boxes_env; do
  oiiotool "scenes/lightmap/${m}.exr" --ch R,G,B --colorconvert linear sRGB \
    -o "docs/images/lightmap-${m//_/-}.png"
done
