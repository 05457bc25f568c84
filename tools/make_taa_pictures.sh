#!/bin/sh
# Regenerates the study tables and pictures of docs/techniques/taa.md: `moire taa-quality` (the
# convergence on a static camera and the moving-camera error, GPU path against the CPU reference's
# 16x16 truth), the cost from `moire bench` (taa beside no AA, MSAA 4x, FSAA 2x and SMAA on the
# checker floor at 1280x720), mosaics of the renders (4x, nearest, so the edges show), and the
# debug views of a moving frame.
# Usage: tools/make_taa_pictures.sh [path/to/moire]   (default build/release/moire)
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
[ -x "$BIN" ] || { echo "build first: cmake --build build/release --target moire" >&2; exit 2; }
OUT=docs/images/taa
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
"$BIN" taa-quality --images "$TMP" > "$OUT/study.md"
"$BIN" bench scenes/checker_floor.json --config none_trilinear --config msaa4 --config fsaa2 \
  --config smaa --config taa --size 1280x720 --frames 5 --throughput-frames 0 --no-cpu \
  > "$OUT/bench.txt"
zoom() {  # zoom OUT IN...: the images side by side, 3x nearest
  o=$1; shift
  oiiotool "$@" --mosaic:pad=4 "$#"x1 --resize:filter=box 300% -o "$o"
}
# Static: truth, none, MSAA 4x, SMAA, TAA after 16 frames.
for s in aa_wheel taa_cube; do
  zoom "$OUT/$s-static.png" "$TMP/$s-truth.png" "$TMP/$s-none.png" "$TMP/$s-msaa.png" \
    "$TMP/$s-smaa.png" "$TMP/$s-taa.png"
done
# Moving, the last frame: truth, none, TAA, TAA with LOD bias -1.
for s in taa_floor taa_cube; do
  zoom "$OUT/$s-moving.png" "$TMP/$s-moving-truth.png" "$TMP/$s-moving-none.png" \
    "$TMP/$s-moving-taa.png" "$TMP/$s-moving-taa_bias.png"
done
# The debug views after 3 orbit frames of taa_cube: the resolve and the history (sRGB PNGs from
# moire), the motion (|x| in red, |y| in green, 1 = 4 px) and the rejected pixels (red).
for v in none history; do
  "$BIN" render scenes/taa_cube.json --frames 3 -o "$TMP/debug-$v.png" \
    --set render.post.taa.debug=$v > /dev/null
done
for v in motion rejected; do
  "$BIN" render scenes/taa_cube.json --frames 3 -o "$TMP/debug-$v.exr" \
    --set render.post.taa.debug=$v > /dev/null
done
oiiotool "$TMP/debug-motion.exr" --abs --mulc 0.25,0.25,0,1 -d uint8 -o "$TMP/debug-motion.png"
oiiotool "$TMP/debug-rejected.exr" -d uint8 -o "$TMP/debug-rejected.png"
zoom "$OUT/taa_cube-debug.png" "$TMP/debug-none.png" "$TMP/debug-history.png" \
  "$TMP/debug-motion.png" "$TMP/debug-rejected.png"
