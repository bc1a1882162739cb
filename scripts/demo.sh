#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the main job on
# the built-in default scene, leaving everything in out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
out=out/demo
mkdir -p "$out"
compress=build/compressor/brt-compress

echo "== default environment: procedural sky, sun at 30 degrees, radiance 1e5"
"$compress" sky -o "$out/sky.exr" --size 1024 512 --sun-elevation 30 --turbidity 3
echo "== SRBF lighting: 642 uniform lobes + 64 free lobes refined with Ceres, energy kept"
"$compress" light "$out/sky.exr" -o "$out/sky_hybrid.brt" --set 642 --free 64 \
  --preview "$out/sky_hybrid_preview.exr" | tee "$out/light_report.txt"
"$compress" info "$out/sky_hybrid.brt" > "$out/sky_hybrid_info.txt"

echo "== meso-structure: simulate a rough plate with holes, compress it into a material"
rm -rf "$out/roughhole_dataset"
"$compress" meso --procedural roughhole -o "$out/roughhole_dataset" --lights icosa:1 --views icosa:1 \
  --res 32 --spp 8 --bounces 3 --specular 0.04 --tint 0.9 0.7 0.5 | tee "$out/meso_report.txt"
"$compress" material "$out/roughhole_dataset" -o "$out/roughhole.brt" --method kcta --clusters 6 \
  --btf-ranks 8,6,12,12,3 --votf-ranks 6,12,12 \
  | tee -a "$out/meso_report.txt"

render=build/renderer/brt-render
echo "== ground truth: path-traced references (256 spp)"
"$render" scenes/cornell_box.json -o "$out/cornell_ref.exr" --spp 256
"$render" scenes/bunny_sky.json -o "$out/bunny_ref.exr" --spp 256
echo "== bi-scale ground truth: a sponge mapped over the bunny as real geometry (scenes/bunny_sponge_small.json)"
bash scripts/build-scenes.sh scenes/bunny_sponge_small.json
"$render" scenes/bunny_sponge_small.json --mode ground-truth -o "$out/bunny_sponge_small_gt.exr" --spp 128
echo "== BRT: the macro transfer of the same scene, rendered by the brt_shading plugin"
"$compress" light scenes/env/sky.exr -o "$out/scene_sky.brt" --set 642 --free 64 > "$out/scene_light_report.txt"
# The default ranks 64,12: with the compression in the Gram metric, higher ranks buy
# little here (BRT vs ground truth at 16 spp: 0.0731; 64,48: 0.0721; 128,48: 0.0721).
"$compress" transfer scenes/bunny_sponge_small.json -o "$out/bunny_sponge_small_transfer.brt" \
  | tee "$out/transfer_report.txt"
brt=(--mode brt --transfer "$out/bunny_sponge_small_transfer.brt" --lighting "$out/scene_sky.brt")
{
  echo "bi-scale path tracing (BTF + VOTF in the path tracer) against the explicit-geometry ground truth:"
  "$render" -q scenes/bunny_sponge_small.json --mode path -o "$out/bunny_sponge_small_path.exr" --spp 64 \
    --reference "$out/bunny_sponge_small_gt.exr"
  echo "BRT (precomputed transfer) against the ground truth, then against bi-scale path tracing:"
  "$render" -q scenes/bunny_sponge_small.json "${brt[@]}" -o "$out/bunny_sponge_small_brt.exr" --spp 16 \
    --reference "$out/bunny_sponge_small_gt.exr"
  "$render" -q scenes/bunny_sponge_small.json "${brt[@]}" -o "$out/bunny_sponge_small_brt_vs_path.exr" --spp 16 \
    --reference "$out/bunny_sponge_small_path.exr"
  echo "BRT frames per second: a camera orbit, then a turning environment (relighting):"
  "$render" -q scenes/bunny_sponge_small.json "${brt[@]}" -o "$out/bunny_sponge_small_orbit.exr" --spp 1 \
    --frames 36 --orbit 360
  "$render" -q scenes/bunny_sponge_small.json "${brt[@]}" -o "$out/bunny_sponge_small_relit.exr" --spp 1 \
    --frames 36 --light-orbit 360
} | tee "$out/brt_report.txt"
echo "== error against render time"
{
  echo "scenes/bunny_sky.json against the 256 spp reference (seed 1 vs seed 0)"
  for spp in 16 64; do
    "$render" -q scenes/bunny_sky.json -o "$out/bunny_${spp}spp.exr" --spp "$spp" --seed 1 \
      --reference "$out/bunny_ref.exr"
  done
} | tee "$out/render_report.txt"

echo
echo "results in $(pwd)/$out:"
ls -1 "$out" | sed 's/^/  /'
