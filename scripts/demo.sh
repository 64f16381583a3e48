#!/usr/bin/env bash
# The main job on the built-in default: the fig6 study (the paper's Figs. 6-8: the 3^3
# checkerboard under five algorithm variants, compared at image and data level), then the
# paper's test volumes, described, the presets, and the 3^3 checkerboard rendered with the
# levoy, splatting and coherent-projection presets (EXR and PNG). Output goes to out/ (or the
# folder given as $1).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out}
mkdir -p "$out"
dvrdiff=build/cli/dvrdiff
"$dvrdiff" --version
"$dvrdiff" study run fig6 -o "$out/fig6"
echo
"$dvrdiff" data checkerboard --n 3 --d 1 --low 0 --high 255 -o "$out/checkerboard.nrrd"
"$dvrdiff" data ramp --n 4 --axis x --low 0 --high 255 -o "$out/ramp.nrrd"
"$dvrdiff" data marschner-lobb --n 41 -o "$out/marschner-lobb.nrrd"
"$dvrdiff" data vfcheckerboard -o "$out/vfcheckerboard.nrrd"
for f in checkerboard ramp marschner-lobb vfcheckerboard; do
  echo
  "$dvrdiff" info "$out/$f.nrrd"
done
brain=/usr/share/doc/libvolpack1-dev/examples/brainsmall.den
if [ -f "$brain" ]; then
  echo
  "$dvrdiff" info "$brain"
fi
echo
"$dvrdiff" presets
echo
"$dvrdiff" plan levoy --records
"$dvrdiff" render levoy -o "$out/levoy.exr" --png "$out/levoy.png" --records "$out/levoy-records.exr" --stats
"$dvrdiff" info "$out/levoy-records.exr" | head -8
"$dvrdiff" render splatting -o "$out/splatting.exr" --png "$out/splatting.png" --stats
"$dvrdiff" render coherent-projection -o "$out/coherent-projection.exr" --png "$out/coherent-projection.png" --stats
