#!/bin/sh
# Regenerates docs/images/texture/*.png (every texture filter on both paths, and the CPU ground
# truth, on scenes/checker_floor.json) and prints the quality table docs/FEATURES.md shows.
# Usage: tools/make_texture_pictures.sh [path/to/moire]   (default build/release/moire)
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
mkdir -p docs/images/texture
"$BIN" texture-quality scenes/checker_floor.json --images docs/images/texture
