#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the report pipeline
# on the built-in default scene (scenes/bunny_sponge_small.json: simulate and compress the
# sponge, parametrise the bunny, fit the lighting, precompute and compress the transfer,
# render the ground truth, bi-scale path tracing and BRT, compare, report) plus the
# stability suite, into out/report/. A second run reuses every step whose inputs and
# settings have not changed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
/usr/bin/python3 report/brt-report run report/configs/demo.json -o out/report
