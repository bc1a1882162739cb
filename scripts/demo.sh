#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the report pipeline
# on the built-in default scene (scenes/bunny_roughhole_small.json: simulate and compress
# the roughhole material, parametrise the bunny, fit the lighting, precompute and compress
# the transfer, render the ground truths, bi-scale path tracing and BRT, compare, again
# under three further environments, report) plus the stability suite, into out/report/. A second run reuses every step whose inputs and
# settings have not changed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
/usr/bin/python3 report/brt-report run report/configs/demo.json -o out/report
