#!/usr/bin/env bash
# Regenerates the pictures of docs/reproduction.md (docs/img/repro-NAME.png): runs each study
# the page reproduces at full size into OUT (default out/doc-images), then draws one contact
# sheet per study from its index (scripts/doc_images.py: renderings, differences, NS/NSD maps),
# and the head with and without REG's jitter (docs/img/jitter-head.png).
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
# REG's jitter on the head (docs/reproduction.md, Fig. 1): fig1's br-A at step 1 without and
# with jitter, and at its own step 0.1.
head=$out/fig1/specs/br-A.json
mkdir -p "$out/jitter"
"$dvrdiff" render "$head" -o "$out/jitter/step01.exr" --png "$out/jitter/step01.png"
"$dvrdiff" render "$head" --set reconstruction.sampling.step=1 -o "$out/jitter/step1.exr" --png "$out/jitter/step1.png"
"$dvrdiff" render "$head" --set reconstruction.sampling.step=1 --set reconstruction.sampling.jitter=1 \
  -o "$out/jitter/step1-jitter.exr" --png "$out/jitter/step1-jitter.png"
/usr/bin/python3 scripts/doc_images.py --jitter "$out/jitter" docs/img/jitter-head.png
