#!/usr/bin/env bash
# The tree's layering and the plugin's contract with hosts, checked (README "Layout"):
#  - core/ includes nothing from compressor/, renderer/ or the plugin; compressor/ and
#    renderer/ include nothing from each other; the plugin includes only core/ and its ABI;
#    the viewer (viewer/) is a host like brt-render: core/ and renderer/, nothing includes it;
#  - the built plugin needs no OpenImageIO, OpenVDB, Embree or Ceres (ldd), and exports its
#    entry point alone (nm -D).
#   check_layers.sh SOURCE_DIR PLUGIN.so
set -u
src=$1
plugin=$2
failed=0
refuse() {  # what, matches
  if [ -n "$2" ]; then
    echo "FAIL: $1:"
    echo "$2"
    failed=1
  fi
}
includes() {  # folder, pattern
  grep -rnE "^#include \"($2)/" "$src/$1" --include='*.h' --include='*.cpp' || true
}
refuse "core/ includes compressor/, renderer/ or plugin/" "$(includes core 'compressor|renderer|plugin')"
refuse "compressor/ includes renderer/ or plugin/" "$(includes compressor 'renderer|plugin')"
refuse "renderer/ includes compressor/" "$(includes renderer 'compressor')"
refuse "plugin/ includes compressor/ or renderer/" "$(includes plugin 'compressor|renderer')"
refuse "viewer/ includes compressor/ or plugin/" "$(includes viewer 'compressor|plugin')"
refuse "core/, compressor/, renderer/ or plugin/ include viewer/" "$(for f in core compressor renderer plugin; do includes $f viewer; done)"
refuse "the plugin needs a heavy library" "$(ldd "$plugin" | grep -iE 'OpenImageIO|openvdb|embree|ceres' || true)"
exported=$(nm -D --defined-only "$plugin" | awk '{print $3}' | grep -v '^$' | sort)
refuse "the plugin exports more than its entry point" "$(echo "$exported" | grep -vx 'brt_shading_plugin_entry' || true)"
if [ "$exported" != "brt_shading_plugin_entry" ]; then
  echo "FAIL: the plugin's exports are: $exported"
  failed=1
fi
[ $failed -eq 0 ] && echo "layers and the plugin's dependencies as designed ($(ldd "$plugin" | wc -l) libraries)"
exit $failed
