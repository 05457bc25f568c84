#!/bin/sh
# Regenerates docs/images/probe/*.png (cube maps rendered from the scene vs the
# ray-traced reflection they approximate) from the shipped scene scenes/env_room.json, and prints
# the error-study table docs/techniques/reflection-probes.md shows.
# Usage: tools/make_probe_pictures.sh [path/to/moire]   (default build/release/moire)
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
OUT=docs/images/probe
mkdir -p "$OUT"
scene=scenes/env_room.json
# The ball's radius is its node's scale (the glTF ball is a unit sphere); a scene-file override
# cannot scale a node, so error-study writes probe-<r>.png and raytraced-<r>.png of each radius.
# FSAA 16 at 4x the size (64 x 64 samples a pixel): the ray-traced truth's own error (its
# distance at 2x the size, the table's last column) is at least 13x below the error it judges at
# every radius; at FSAA 16 alone it was not at r = 0.1, at FSAA 4 not for r <= 0.25. About 8 min.
"$BIN" envmap error-study "$scene" --sizes 0.1,0.25,0.5,1.0,1.5 --fsaa 16 --supersample 4 \
  --images "$OUT"
# The probe-mapped ball on both paths at the shipped radius (1.0), and the ray-traced reference.
"$BIN" render "$scene" -o "$OUT/room-probe-gpu.png" --backend gpu
"$BIN" render "$scene" -o "$OUT/room-probe-cpu.png" --backend cpu
"$BIN" render "$scene" -o "$OUT/room-raytraced-cpu.png" --backend cpu \
  --set render.environment.reflection=raytrace
