#!/usr/bin/env bash
# Regenerates the pictures in docs/images/ from the shipped scenes (docs/techniques/*.md show them).
# Usage: tools/make_pictures.sh [build dir, default build/release]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin="${1:-build/release}/moire"
[[ -x "$bin" ]] || { echo "build first: tools/dev setup" >&2; exit 2; }
mkdir -p docs/images
"$bin" render scenes/default.json -o docs/images/default-gpu.png
"$bin" render scenes/default.json -o docs/images/default-cpu.png --backend cpu
# The difference is small; scale the heat map so that 8 steps of 255 show as white.
"$bin" compare docs/images/default-gpu.png docs/images/default-cpu.png \
  --heatmap docs/images/default-diff.png --heatmap-scale 0.0314 --max-abs 0.0314 --max-fail-percent 100 || true
# Post-processing AA (issue 6): the post_aa scene without and with FXAA (HUD after the AA), and
# FXAA's edge view.
"$bin" render scenes/post_aa.json -o docs/images/post-none.png --set render.post.method=none \
  --set render.post.overlay=true
"$bin" render scenes/post_aa.json -o docs/images/post-fxaa.png --set render.post.overlay=true
"$bin" render scenes/post_aa.json -o docs/images/post-edges.png --set render.post.fxaa.debug_edges=true
