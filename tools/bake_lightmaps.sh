#!/usr/bin/env bash
# Re-bakes the light maps committed beside scenes/lightmap/lightmap.gltf
# (docs/techniques/light-maps.md): ambient occlusion (*_ao.exr) and diffuse irradiance from the
# environment of scenes/lightmap_env.json (*_env.exr) of the floor and of the boxes over TEXCOORD_1, 128 x 128,
# 256 rays per texel, seed 1. Deterministic: the same build writes the same files for any
# thread count.
# Usage: tools/bake_lightmaps.sh [build dir, default build/release]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin="${1:-build/release}/moire"
[[ -x "$bin" ]] || { echo "build first: tools/dev setup" >&2; exit 2; }
for m in floor boxes; do
  "$bin" bake lightmap scenes/lightmap.json --material "$m" --mode ao --size 128 --samples 256 \
    --distance 1.5 --seed 1 -o "scenes/lightmap/${m}_ao.exr"
  "$bin" bake lightmap scenes/lightmap_env.json --material "$m" --mode irradiance --size 128 \
    --samples 256 --seed 1 -o "scenes/lightmap/${m}_env.exr"
done
