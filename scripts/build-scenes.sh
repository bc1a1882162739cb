#!/usr/bin/env bash
# Builds the assets (macro meshes and bi-scale materials) that committed scenes refer to:
#   bash scripts/build-scenes.sh [--no-brt] [SCENE.json ...]   (default: every scene in scenes/)
# Assets go to assets/ next to the scene (scenes/assets/, not committed), built by the
# recipes in recipes.json beside it (brt-compress argument lists). An asset whose recipe,
# tool version and inputs have not changed since it was built is reused; anything else
# rebuilds it. The scenes' "brt" keys' lighting and transfer are built last, unless
# --no-brt (minutes each). This is `brt-report assets`; it needs a built brt-compress
# (bash scripts/build.sh, or BRT_COMPRESS=path).
set -euo pipefail
exec /usr/bin/python3 "$(dirname "$0")/../report/brt-report" assets "$@"
