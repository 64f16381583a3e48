#!/usr/bin/env bash
# Regenerates the pictures of docs/reproduction.md (docs/img/repro-NAME.png): runs each study
# the page reproduces at full size into OUT (default out/doc-images), then draws one contact
# sheet per study from its index (scripts/doc_images.py: renderings, differences, NS/NSD maps).
# Needs a Release build (scripts/build.sh release) and Pillow (python3-pil). About a minute on
# two cores. Exit codes: those of dvrdiff study run and doc_images.py (0 ok, 2 usage, ...).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/doc-images}
dvrdiff=build/cli/dvrdiff
studies=(fig1 fig5 fig6 fig9 fig10 fig11 fig11-readings fig12 fig15 ray-vs-splat)
mkdir -p "$out"
for s in "${studies[@]}"; do
  echo "doc-images.sh: study $s" >&2
  "$dvrdiff" study run "$s" -o "$out/$s" > "$out/$s.log"
done
/usr/bin/python3 scripts/doc_images.py "$out" docs/img "${studies[@]}"
