#!/usr/bin/env bash
# Fuzzes every file reader under AddressSanitizer and UndefinedBehaviorSanitizer: builds
# tests/fuzz/reader_fuzz.cpp into build-asan/ and feeds each reader (lighting, tensor,
# material and transfer assets, .npy, DFMF, scene JSON, dataset manifests, OBJ and PLY
# meshes, transfer checkpoint records) ITERATIONS mutated inputs (default 100000), then
# brt-report's config reader as many (tests/fuzz/config_fuzz.py). Any escape other than a
# named refusal, any sanitizer report, ends it with a non-zero exit.
#   bash scripts/fuzz.sh [ITERATIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
iterations=${1:-100000}
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" > /dev/null
cmake --build build-asan -j "$(nproc)" --target brt_reader_fuzz
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 OMP_WAIT_POLICY=PASSIVE \
  build-asan/tests/brt_reader_fuzz --iterations "$iterations"
/usr/bin/python3 tests/fuzz/config_fuzz.py --iterations "$iterations"
