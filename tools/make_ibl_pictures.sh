#!/bin/sh
# Regenerates the pictures of docs/techniques/image-based-lighting.md: the shipped scene
# scenes/pbr_materials.json lit by a Poly Haven map (GPU path beside the CPU reference), and the
# shared Khronos models WaterBottle, Avocado, SheenChair and ToyCar under the three shared Poly
# Haven maps, GPU
# then CPU per map. The maps and models are read from ../shared/assets (never copied into the repo).
# Usage: tools/make_ibl_pictures.sh [path/to/moire]   (default build/release/moire)
set -eu
cd "$(dirname "$0")/.."
BIN=${1:-build/release/moire}
[ -x "$BIN" ] || { echo "build first: cmake --build build/release --target moire" >&2; exit 2; }
ASSETS=${MOIRE_ASSETS:-../shared/assets}
[ -d "$ASSETS/env/polyhaven" ] || { echo "$ASSETS/env/polyhaven not found" >&2; exit 2; }
out=docs/images/ibl
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
lit="--set render.shading=pbr --set render.environment.lighting.enabled=true"
venice="$ASSETS/env/polyhaven/venice_sunset_1k.hdr"
for b in gpu cpu; do
  # shellcheck disable=SC2086
  "$BIN" render scenes/pbr_materials.json --backend $b $lit \
    --set "render.environment.map=$venice" --set render.environment.background=true \
    -o "$tmp/spheres-$b.png" >/dev/null
done
oiiotool "$tmp/spheres-gpu.png" "$tmp/spheres-cpu.png" --mosaic 2x1 -o "$out/ibl_spheres-pair.png"
tiles=""
for model in WaterBottle Avocado SheenChair ToyCar; do
  for map in venice_sunset potsdamer_platz studio_small_03; do
    for b in gpu cpu; do
      # shellcheck disable=SC2086
      "$BIN" render "$ASSETS/models/$model/glTF/$model.gltf" --backend $b $lit \
        --set light.enabled=false --set image.width=192 --set image.height=192 \
        --set "render.environment.map=$ASSETS/env/polyhaven/${map}_1k.hdr" \
        --set render.environment.background=true -o "$tmp/$model-$map-$b.png" >/dev/null
      tiles="$tiles $tmp/$model-$map-$b.png"
    done
  done
done
# shellcheck disable=SC2086
oiiotool $tiles --mosaic 6x4 -o "$out/ibl_models.png"
echo "wrote $out/ibl_spheres-pair.png $out/ibl_models.png"
