#!/bin/sh
# Regenerates docs/images/aa/*.png (geometry AA: every shipped aa_* scene without AA,
# with hardware MSAA 4x, the emulated ordered 2x2 grid and RGSS, FSAA 4, and the CPU ground
# truth; the sample patterns) and prints the quality tables
# docs/techniques/msaa-and-sample-patterns.md and docs/techniques/alpha-to-coverage.md show.
# Usage: tools/make_aa_pictures.sh [path/to/moire]   (default build/release/moire)
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
OUT=docs/images/aa
mkdir -p "$OUT"
"$BIN" patterns -o "$OUT/patterns.png"
for s in near_horizontal near_vertical diagonal45 thin wheel; do
  scene=scenes/aa_$s.json
  "$BIN" render "$scene" -o "$OUT/$s-none.png" --set render.aa.method=none
  "$BIN" render "$scene" -o "$OUT/$s-msaa4.png" --set render.aa.samples=4
  for p in ordered_grid rgss; do
    "$BIN" render "$scene" -o "$OUT/$s-emulated-$p.png" --set render.aa.samples=4 \
      --set render.aa.pattern=$p --set render.aa.sample_locations=emulated
  done
  "$BIN" render "$scene" -o "$OUT/$s-fsaa4.png" --set render.aa.method=fsaa \
    --set render.aa.fsaa_factor=4
  # The picture of the ground truth: the CPU reference with FSAA 16 x MSAA 4 (1024 samples per
  # pixel, box filter; render.aa.fsaa_factor stops at 16). The table's ground truth is
  # renderAaGroundTruth: 32 x 32 stratified samples, one per cell.
  "$BIN" render "$scene" -o "$OUT/$s-ground_truth.png" --backend cpu \
    --set render.aa.method=fsaa --set render.aa.fsaa_factor=16 --set render.aa.samples=4
done
# Alpha-tested geometry: the cut-out tree with the alpha test alone (MSAA 4 tests alpha once per
# pixel), alpha to coverage, sample-rate shading (CPU reference: shaded per sample), FSAA 4.
scene=scenes/aa_foliage.json
"$BIN" render "$scene" -o "$OUT/foliage-msaa4.png" --set render.aa.samples=4
"$BIN" render "$scene" -o "$OUT/foliage-a2c.png" --set render.aa.samples=4 \
  --set render.aa.alpha_to_coverage=true
"$BIN" render "$scene" -o "$OUT/foliage-sample_shading.png" \
  --set render.aa.samples=4 --set render.aa.sample_shading=true
"$BIN" render "$scene" -o "$OUT/foliage-fsaa4.png" --set render.aa.method=fsaa \
  --set render.aa.fsaa_factor=4
"$BIN" render "$scene" -o "$OUT/foliage-ground_truth.png" --backend cpu \
  --set render.aa.method=fsaa --set render.aa.fsaa_factor=16 --set render.aa.samples=4
"$BIN" aa-quality --geometry scenes/aa_foliage.json
# AlphaBlendModeTest (Khronos sample model, ../shared/assets, not shipped): its MASK planes
# (cutoffs 0.25, 0.5, 0.75) and BLEND plane at 192 x 108, through a scene file made here.
assets=${MOIRE_ASSETS:-../shared/assets}
abm=$(mktemp -d)
trap 'rm -rf "$abm"' EXIT
cat >"$abm/abm.json" <<JSON
{
  "gltf": "$(cd "$assets" && pwd)/models/AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf",
  "image": {"width": 192, "height": 108},
  "light": {"enabled": false},
  "camera": {"position": [0, 1.15, 6.0], "target": [0, 1.1, 0]}
}
JSON
"$BIN" render "$abm/abm.json" -o "$OUT/abm-msaa4.png" --set render.aa.samples=4
"$BIN" render "$abm/abm.json" -o "$OUT/abm-a2c.png" --set render.aa.samples=4 \
  --set render.aa.alpha_to_coverage=true
"$BIN" render "$abm/abm.json" -o "$OUT/abm-sample_shading.png" --set render.aa.samples=4 \
  --set render.aa.sample_shading=true
"$BIN" render "$abm/abm.json" -o "$OUT/abm-fsaa4.png" --set render.aa.method=fsaa \
  --set render.aa.fsaa_factor=4
"$BIN" render "$abm/abm.json" -o "$OUT/abm-ground_truth.png" --backend cpu \
  --set render.aa.method=fsaa --set render.aa.fsaa_factor=16 --set render.aa.samples=4
"$BIN" aa-quality --geometry "$abm/abm.json"
"$BIN" aa-quality --geometry scenes/aa_near_horizontal.json scenes/aa_near_vertical.json \
  scenes/aa_diagonal45.json scenes/aa_thin.json scenes/aa_wheel.json
