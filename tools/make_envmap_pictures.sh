#!/usr/bin/env bash
# Regenerates the environment-map pictures in docs/images/ (docs/FEATURES.md, "Environment maps"):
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
