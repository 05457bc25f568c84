#!/bin/sh
# Regenerates the pictures and the study table of docs/techniques/procedural-textures.md from the
# shipped scenes (tools/make_scenes.py procedural_scenes): `moire procedural-quality` renders every
# method on the GPU path and the supersampled CPU truth; per pattern, one mosaic of the truth, no
# AA, MSAA 4x, sample shading, FXAA and the analytic prefilter (left to right, top to bottom),
# and the far floor magnified 3x (nearest) so the aliasing and the blur are visible.
# Then the same for relief mapping (docs/techniques/relief-mapping.md, docs/images/relief): the
# study of scenes/relief.json and scenes/relief_plain.json (truth 32x32), one mosaic per scene
# and the cube's relief silhouettes magnified 3x. RELIEF_ONLY=1 skips the procedural part.
# Usage: tools/make_procedural_pictures.sh [path/to/moire]   (default build/release/moire)
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
[ -x "$BIN" ] || { echo "build first: cmake --build build/release --target moire" >&2; exit 2; }
OUT=docs/images/procedural
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
[ "${RELIEF_ONLY:-0}" = 1 ] || "$BIN" procedural-quality --images "$TMP" > "$OUT/study.md"
[ "${RELIEF_ONLY:-0}" = 1 ] || for p in checker stripes noise; do
  s="$TMP/procedural_$p"
  oiiotool "$s-truth.png" "$s-none.png" "$s-msaa_4x.png" "$s-msaa_4x___sample_shading.png" \
    "$s-fxaa.png" "$s-analytic_prefilter.png" --mosaic:pad=4 3x2 -o "$OUT/$p-mosaic.png"
  # The band just below the horizon (rows 78..108 of 180), left half, 3x.
  for m in truth none msaa_4x fxaa analytic_prefilter; do
    oiiotool "$s-$m.png" --cut 160x30+0+78 --resize:filter=box 480x90 -o "$TMP/z-$m.png"
  done
  oiiotool "$TMP/z-truth.png" "$TMP/z-none.png" "$TMP/z-msaa_4x.png" "$TMP/z-fxaa.png" \
    "$TMP/z-analytic_prefilter.png" --mosaic:pad=4 1x5 -o "$OUT/$p-far-zoom.png"
done

OUT=docs/images/relief
mkdir -p "$OUT"
"$BIN" procedural-quality scenes/relief.json scenes/relief_plain.json --truth-samples 32 \
  --images "$TMP" > "$OUT/study.md"
for p in relief relief_plain; do
  s="$TMP/$p"
  oiiotool "$s-truth.png" "$s-none.png" "$s-msaa_4x.png" "$s-msaa_4x___sample_shading.png" \
    "$s-fsaa_2x.png" "$s-smaa_high.png" --mosaic:pad=4 3x2 -o "$OUT/$p-mosaic.png"
  # The cube's top edge and the floor behind it (relief silhouettes, shadows, far tiles), 3x.
  for m in truth none msaa_4x msaa_4x___sample_shading fsaa_2x smaa_high; do
    oiiotool "$s-$m.png" --cut 120x40+110+30 --resize:filter=box 360x120 -o "$TMP/z-$m.png"
  done
  oiiotool "$TMP/z-truth.png" "$TMP/z-none.png" "$TMP/z-msaa_4x.png" \
    "$TMP/z-msaa_4x___sample_shading.png" "$TMP/z-fsaa_2x.png" "$TMP/z-smaa_high.png" \
    --mosaic:pad=4 2x3 -o "$OUT/$p-zoom.png"
done
