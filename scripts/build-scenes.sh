#!/usr/bin/env bash
# Builds the assets (macro meshes and bi-scale materials) that committed scenes refer to:
#   bash scripts/build-scenes.sh [SCENE.json ...]      (default: every scene in scenes/)
# Assets go to assets/ next to the scene (scenes/assets/, not committed). An asset whose recipe (the brt-compress
# commands below) has not changed since it was built is skipped; a changed recipe rebuilds
# it. Needs a built brt-compress (bash scripts/build.sh).
set -euo pipefail
scene_args=()
for a in "$@"; do scene_args+=("$(realpath -m "$a")"); done
compress_arg="$(realpath -m "${BRT_COMPRESS:-$(dirname "$0")/../build/compressor/brt-compress}")"
cd "$(dirname "$0")/.."
COMPRESS="$compress_arg"
[[ -x "$COMPRESS" ]] || { echo "build-scenes: $COMPRESS not found: run bash scripts/build.sh first" >&2; exit 1; }

# Recipes: asset path (relative to the scene's folder) -> brt-compress commands, run there.
# Materials used against a ground truth are simulated from the tile geometry the ground
# truth rebuilds (--voxel is recorded in the material).
declare -A RECIPE
full_material() {  # NAME GENERATOR [extra meso options]: bonn81 x bonn81, 32^2 texels
  local name=$1 generator=$2
  shift 2
  RECIPE["assets/$name.brt"]="meso --procedural $generator --voxel 0.03125 $* --lights bonn81 --views bonn81 \
--res 32 --spp 8 --bounces 2 -o assets/${name}_dataset
material assets/${name}_dataset -o assets/$name.brt"
}
RECIPE[assets/bunny_l0.obj]="mesh meshes/bunny.obj -o assets/bunny_l0.obj"
RECIPE[assets/bunny_l2.obj]="mesh meshes/bunny.obj --subdivide 2 -o assets/bunny_l2.obj"
RECIPE[assets/teapot_l2.obj]="mesh meshes/teapot.obj --subdivide 2 -o assets/teapot_l2.obj"
RECIPE[assets/cloth.obj]="mesh --procedural cloth -o assets/cloth.obj"
# The bi-scale scenes' ground: BRT keeps its shadows at its vertices, so it is fine
# (0.05 apart) where the objects stand and coarse further out.
RECIPE[assets/ground_graded.obj]="mesh --procedural plane --size 100 --fine 2.4 --quads 48 -o assets/ground_graded.obj"
RECIPE[assets/plane.obj]="mesh --procedural plane --size 4 --quads 80 -o assets/plane.obj"
full_material sponge sponge --albedo 0.75 --tint 1 0.85 0.55
full_material fiber fiber --albedo 0.7 --tint 0.55 0.65 1
full_material wool wool --albedo 0.8 --tint 1 0.6 0.6
full_material roughhole roughhole --albedo 0.6 --specular 0.04 --roughness 0.3
RECIPE[assets/sponge_small.brt]="meso --procedural sponge --voxel 0.0625 --albedo 0.75 --tint 1 0.85 0.55 \
--lights icosa:1 --views icosa:1 --res 16 --spp 4 --bounces 1 -o assets/sponge_small_dataset
material assets/sponge_small_dataset --clusters 4 --btf-ranks 8,6,8,8,3 --votf-ranks 6,8,8 -o assets/sponge_small.brt"

scenes=("${scene_args[@]+"${scene_args[@]}"}")
((${#scenes[@]})) || scenes=("$PWD"/scenes/*.json)
# Assets are built in the folder of the scene that refers to them (recipes read meshes/
# from there too), so a copy of a scene folder builds its own.
declare -A folder_of
for scene in "${scenes[@]}"; do
  [[ -f "$scene" ]] || { echo "build-scenes: $scene: no such scene file" >&2; exit 1; }
  dir=$(dirname "$scene")
  while read -r asset; do folder_of["$dir/$asset"]="$dir"; done < <(grep -o '"assets/[^"]*"' "$scene" | tr -d '"' | sort -u)
done
((${#folder_of[@]})) || { echo "build-scenes: the scenes refer to no assets/ files"; exit 0; }

version=$("$COMPRESS" --version)
for path in $(printf '%s\n' "${!folder_of[@]}" | sort); do
  dir="${folder_of[$path]}"
  asset="${path#"$dir"/}"
  recipe="${RECIPE[$asset]:-}"
  [[ -n "$recipe" ]] || { echo "build-scenes: no recipe for $asset (add one to $0)" >&2; exit 1; }
  mkdir -p "$dir/assets/.recipes"
  stamp="$dir/assets/.recipes/$(basename "$asset").txt"
  wanted="$version"$'\n'"$recipe"
  if [[ -e "$path" && -f "$stamp" && "$(cat "$stamp")" == "$wanted" ]]; then
    echo "build-scenes: $path is up to date"
    continue
  fi
  echo "build-scenes: building $path"
  start=$SECONDS
  rm -f "$stamp"
  while read -r command; do
    # Outputs of an older recipe are replaced (brt-compress refuses to overwrite).
    for out in $(grep -o -- '-o [^ ]*' <<<"$command" | cut -c4-); do rm -rf "${dir:?}/$out"; done
    (cd "$dir" && eval "\"$COMPRESS\" $command")
  done <<<"$recipe"
  printf '%s' "$wanted" >"$stamp"
  echo "build-scenes: $path built in $((SECONDS - start)) s"
done
