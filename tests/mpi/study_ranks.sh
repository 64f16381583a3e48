#!/usr/bin/env bash
# A study run over MPI ranks writes what one process writes: the same files with the same
# bytes, except the timings a run measures (render_ms, metrics_ms, "N.NN s"), which are
# blanked before comparing. Then a rank that fails ends the whole job without an output folder.
# Usage: study_ranks.sh DVRDIFF MPIEXEC STUDY SCALE RANKS...
set -euo pipefail
dvrdiff=$1 mpiexec=$2 study=$3 scale=$4
shift 4
work=$(mktemp -d "${TMPDIR:-/tmp}/dvrdiff-mpi-XXXXXX")
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# Timings differ from run to run: blank them in every text file.
normalise() {
  find "$1" -type f \( -name '*.json' -o -name '*.txt' -o -name '*.html' \) -print0 |
    xargs -0 sed -i -E -e 's/("[a-z_]*_ms[A-Za-z_]*": )[0-9.e+-]+/\1T/g' \
                       -e 's/[0-9]+\.[0-9]+ s$/T s/' -e 's/[0-9]+\.[0-9]+ s</T s</g'
}
cd "$work"
"$dvrdiff" study run "$study" --scale "$scale" -o out > single.log
mv out single
normalise single
for n in "$@"; do
  "$mpiexec" -n "$n" "$dvrdiff" study run "$study" --scale "$scale" -o out > "ranks$n.log"
  normalise out
  if ! diff -r single out > "diff$n.txt"; then
    echo "study run $study over $n ranks differs from one process:" >&2
    head -40 "diff$n.txt" >&2
    exit 1
  fi
  grep -q "wrote out/index.html" "ranks$n.log" || { echo "rank 0 did not say it wrote the study" >&2; exit 1; }
  # The items were spread: as many different ranks ran them as there were workers (or items).
  workers=$(grep "^ran on $n ranks" "ranks$n.log" | grep -o "on rank [0-9]*" | sort -u | wc -l)
  items=$(grep "^ran on $n ranks" "ranks$n.log" | grep -o "on rank [0-9]*" | wc -l)
  want=$(( n - 1 < items ? n - 1 : items ))
  if [ "$workers" -ne "$want" ] || grep "^ran on" "ranks$n.log" | grep -q "on rank 0\b"; then
    echo "over $n ranks, $workers ranks ran the $items items (expected $want, none on rank 0):" >&2
    grep "^ran on" "ranks$n.log" >&2
    exit 1
  fi
  rm -rf out
done
# Failures: a volume file that is not there (every rank finds it missing before rendering),
# and one that is not a volume (a worker fails inside its item, rank 0 stops the others).
head -c 100 /dev/zero > corrupt.nrrd
for volume in no-such-volume.nrrd corrupt.nrrd; do
  cat > broken.json <<JSON
{"name": "broken", "title": "broken", "base": {"scene": {"volume": {"file": "$volume"}}},
 "images": [{"id": "A", "spec": {}}, {"id": "B", "spec": {"image": {"width": 64}}}],
 "comparisons": [{"name": "A-B", "inputs": ["A", "B"]}]}
JSON
  set +e
  "$mpiexec" -n "${1:-2}" "$dvrdiff" study run broken.json -o failed > failed.log 2>&1
  code=$?
  set -e
  left=$(ls -d failed* .failed* 2>/dev/null | grep -v '^failed.log$' || true)
  if [ "$code" -eq 0 ] || [ -n "$left" ]; then
    echo "a failing distributed study ($volume) exited $code and left: $left" >&2
    cat failed.log >&2
    exit 1
  fi
  grep -q "$volume" failed.log || { echo "the failure does not name $volume:" >&2; cat failed.log >&2; exit 1; }
done
echo "study run $study: the same output on 1 and $* ranks; a failing job exits $code with no output"
