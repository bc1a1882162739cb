#!/usr/bin/env bash
# cmake --install of a built tree into a fresh prefix, then a tiny host outside brt built
# against it with find_package(brt) (tests/install/tiny_host), run, and the installed
# brt-render finding the installed plugin.  Usage: check_install.sh BUILD_DIR
set -euo pipefail
build=$1
source=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > /dev/null
for f in bin/brt-compress bin/brt-render bin/brt-report lib/brt/python/brt_report/pipeline.py \
         lib/brt/python/brt_report/report-config.schema.json share/brt/schemas/scene.schema.json \
         lib/brt/brt_shading.so include/brt/shading_plugin.h lib/cmake/brt/brtConfig.cmake; do
  [[ -e "$work/prefix/$f" ]] || { echo "not installed: $f"; exit 1; }
done
# The optional programs, where this build has them.
for f in brt-compress-mpi brt-view; do
  if [[ -e "$build/compressor/$f" || -e "$build/viewer/$f" ]]; then
    [[ -e "$work/prefix/bin/$f" ]] || { echo "not installed: bin/$f"; exit 1; }
  fi
done
# The installed brt-view runs (its libraries found).
if [[ -e "$work/prefix/bin/brt-view" ]]; then
  "$work/prefix/bin/brt-view" --version | grep -q "^brt-view "
fi
# The installed brt-report finds its package and the installed tools beside it.
if ! env -u BRT_COMPRESS -u BRT_RENDER "$work/prefix/bin/brt-report" run /nonexistent.json -o "$work/r" 2> "$work/report.log"; then
  grep -q "/nonexistent.json: cannot read" "$work/report.log" || { cat "$work/report.log"; exit 1; }
else
  echo "brt-report accepted a missing config"; exit 1
fi
cmake -S "$source/tiny_host" -B "$work/host" -DCMAKE_PREFIX_PATH="$work/prefix" > /dev/null
cmake --build "$work/host" > /dev/null
out=$("$work/host/tiny_host")
echo "$out"
minor=$(sed -n 's/^#define BRT_SHADING_ABI_MINOR \([0-9]*\)$/\1/p' "$work/prefix/include/brt/shading_plugin.h")
grep -q "plugin brt_shading, ABI 1.$minor," <<< "$out"
grep -q "create refused: parameters: material: missing" <<< "$out"
# The installed brt-render looks in ../lib/brt: a brt-mode render gets as far as the
# plugin's own refusal of a missing transfer, not "plugin not found".
cat > "$work/scene.json" <<'SCENE'
{"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
 "materials": {"p": {"type": "plugin", "plugin": "brt_shading", "parameters": {"tile_size": 1}}},
 "objects": []}
SCENE
if "$work/prefix/bin/brt-render" -q "$work/scene.json" -o "$work/out.exr" > "$work/render.log" 2>&1; then
  echo "brt-render accepted plugin parameters without a material"; exit 1
fi
cat "$work/render.log"
grep -q "plugin 'brt_shading' refused its parameters: parameters: material: missing" "$work/render.log"
echo "install ok"
