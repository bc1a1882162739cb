#!/usr/bin/env bash
# pip install ./report into a fresh environment (its Python dependencies from the system's
# site packages, nothing fetched), then the installed brt-report entry point: its help, and
# a bad config refused naming the key (the config schema travels with the package).
#   check_pip_install.sh SOURCE_DIR BRT_COMPRESS BRT_RENDER
set -euo pipefail
source=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$source/report" "$work/report"  # pip builds in place: the source tree stays clean
/usr/bin/python3 -m venv --system-site-packages "$work/env"
"$work/env/bin/pip" install --quiet --no-deps --no-build-isolation --no-index "$work/report" > "$work/pip.log" 2>&1 ||
  { cat "$work/pip.log"; exit 1; }
"$work/env/bin/brt-report" --help | grep -q "usage: brt-report"
cat > "$work/bad.json" <<'CONFIG'
{"scenes": [{"scene": "x.json", "ground_truth_spp": "many"}]}
CONFIG
if BRT_COMPRESS=$2 BRT_RENDER=$3 "$work/env/bin/brt-report" run "$work/bad.json" -o "$work/out" 2> "$work/err.log"; then
  echo "the installed brt-report accepted a bad config"; exit 1
fi
grep -q "bad.json: scenes\[0\].ground_truth_spp: expected a whole number" "$work/err.log" || { cat "$work/err.log"; exit 1; }
echo "pip install ok"
