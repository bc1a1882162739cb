#!/usr/bin/env bash
# Configures and builds brt in Release into build/ (ccache is used when present).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
