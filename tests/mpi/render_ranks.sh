#!/usr/bin/env bash
# A brick-parallel render over MPI ranks gives the render of the whole volume: the image
# within 1e-6 per channel and the same number of sample records, for a NRRD file read by
# byte ranges (each rank reads only its brick, which --stats shows), for a generated
# volume, and for VolPack's MRI head read whole and cut (when Debian's example is installed). Then a rank that cannot read
# its brick ends the whole job, naming the file, and no output is left.
# Usage: render_ranks.sh DVRDIFF MPIEXEC PYTHON RANKS...
set -euo pipefail
dvrdiff=$1 mpiexec=$2 python=$3
shift 3
work=$(mktemp -d "${TMPDIR:-/tmp}/dvrdiff-mpi-render-XXXXXX")
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cd "$work"
"$dvrdiff" data marschner-lobb --n 48 -o ml.nrrd > /dev/null

# check NAME SINGLE.exr RANKS.exr SINGLE-records.exr RANKS-records.exr STATS.json N [BOUND]
check() {
  "$dvrdiff" compare "$2" "$3" --format json > cmp.json
  "$python" - "$1" cmp.json "$6" "$7" "${8:-1e-6}" <<'EOF'
import json, sys
name, cmp_file, stats_file, n = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
bound = float(sys.argv[5])
cmp = json.load(open(cmp_file))
# The largest per-channel difference (0-1 scale).
channels = cmp["pairs"][0]["image"]["channels"]
worst = max(channels[c]["max_abs"] for c in "RGBA")
if worst > bound:
    sys.exit(f"{name} over {n} ranks: images differ by {worst} (expected <= {bound})")
stats = json.load(open(stats_file))
if stats["ranks"] != n or len(stats["bricks"]) != n:
    sys.exit(f"{name}: --stats says {stats['ranks']} ranks, {len(stats['bricks'])} bricks (expected {n})")
if sorted(stats["visibility_order"]) != list(range(n)):
    sys.exit(f"{name}: visibility order {stats['visibility_order']}")
print(f"{name} over {n} ranks: largest difference {worst}")
EOF
  a=$("$dvrdiff" info "$4" | grep -o "^samples: [0-9]* total" | head -1)
  b=$("$dvrdiff" info "$5" | grep -o "^samples: [0-9]* total" | head -1)
  if [ -z "$a" ] || [ "$a" != "$b" ]; then
    echo "$1 over $7 ranks: records '$b' (expected '$a', as one process)" >&2
    exit 1
  fi
}

# The preset and settings run_case renders with (the ray caster's CF unless set otherwise),
# and the largest difference it accepts.
preset=(levoy --set "reconstruction.sampling.pattern=CF")
bound=1e-6
run_case() {  # NAME VOLUME-SETTINGS...
  local name=$1
  shift
  "$dvrdiff" render "${preset[@]}" --set image.width=64 --set image.height=64 --set "view.eye=[1.9,1.2,2.3]" \
    "$@" -o single.exr --records single-rec.exr > /dev/null
  for n in "${case_ranks[@]}"; do
    "$mpiexec" -n "$n" "$dvrdiff" render "${preset[@]}" --set image.width=64 --set image.height=64 \
      --set "view.eye=[1.9,1.2,2.3]" "$@" -o "r$n.exr" --records "r$n-rec.exr" --stats > "stats$n.json"
    check "$name" single.exr "r$n.exr" single-rec.exr "r$n-rec.exr" "stats$n.json" "$n" "$bound"
    # Without records the image is composited over the ranks (radix-k; up to 8 ranks one
    # round, direct send): the same bits as on rank 0.
    "$mpiexec" -n "$n" "$dvrdiff" render "${preset[@]}" --set image.width=64 --set image.height=64 \
      --set "view.eye=[1.9,1.2,2.3]" "$@" -o "b$n.exr" --stats > "bstats$n.json"
    grep -q '"compositing":"radix-k"' "bstats$n.json" || { echo "$name over $n ranks: not composited by radix-k" >&2; exit 1; }
    check "$name, by radix-k" "r$n.exr" "b$n.exr" single-rec.exr single-rec.exr "bstats$n.json" "$n" 0
  done
}
ranks=("$@")
case_ranks=("${ranks[@]}")  # the rank counts run_case runs

run_case "Marschner-Lobb NRRD" --set scene.volume.file=ml.nrrd \
  --set "classification.opacity=[[0,0],[0.45,0],[1,0.5]]" --set "classification.surface.type=none"
# Read by byte ranges: every rank read less than the whole file's samples.
"$python" - "stats${ranks[-1]}.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
whole = 48 ** 3 * 4
for b in s["bricks"]:
    if b["whole_file"] or not 0 < b["bytes_read"] < whole:
        sys.exit(f"rank {b['rank']} read {b['bytes_read']} bytes, whole_file {b['whole_file']} (expected a part of {whole})")
EOF

# Binary swap (--radix 2): log2 N rounds of pairwise exchanges, another grouping of the same
# compositing, within 1e-6 of one process too.
for n in "${ranks[@]}"; do
  [ "$n" -ge 4 ] || continue
  "$mpiexec" -n "$n" "$dvrdiff" render "${preset[@]}" --set image.width=64 --set image.height=64 \
    --set "view.eye=[1.9,1.2,2.3]" --set scene.volume.file=ml.nrrd --set "classification.opacity=[[0,0],[0.45,0],[1,0.5]]" \
    --set "classification.surface.type=none" --radix 2 -o "s$n.exr" --stats > "sstats$n.json"
  "$python" - "sstats$n.json" "$n" <<'EOF'
import json, math, sys
s, n = json.load(open(sys.argv[1])), int(sys.argv[2])
if s["radix_rounds"] != [2] * int(round(math.log2(n))):
    sys.exit(f"--radix 2 over {n} ranks: rounds {s['radix_rounds']} (expected binary swap)")
EOF
  check "Marschner-Lobb NRRD, binary swap" single.exr "s$n.exr" single-rec.exr single-rec.exr "sstats$n.json" "$n"
done

# A generated volume (the preset's own checkerboard): each rank generates only its brick.
run_case "the default checkerboard"

head=/usr/share/doc/libvolpack1-dev/examples/brainsmall.den
if [ -f "$head" ]; then
  run_case "brainsmall.den" --set "scene.volume.file=$head" \
    --set "classification.opacity=[[0,0],[40,0],[100,0.05],[255,0.2]]" --set "classification.surface.type=none"
else
  echo "skipped the MRI head: $head is not installed (Debian's libvolpack1-dev)"
fi

# Coherent projection: each rank projects the cells of its brick. Gaussian splatting: each
# splats the voxels of its slab (bricks cut across the view's principal axis). On the fewest
# and the most ranks (the split and the compositing are the ray caster's, tested above).
case_ranks=("${ranks[0]}" "${ranks[-1]}")
preset=(coherent-projection)
run_case "coherent projection of the Marschner-Lobb NRRD" --set scene.volume.file=ml.nrrd \
  --set "classification.opacity=[[0,0],[0.45,0],[1,0.5]]"
# A pixel composites a hundred splats and more, each rounded to float32 (the opacity
# precision), and the shares round in another order: up to 2e-6 here, 1.3e-6 on the head
# with 271 splats a pixel; float64 opacity gives 6e-8, the output's rounding.
preset=(splatting --set classification.color_domain=NAS)
bound=1e-5
run_case "Gaussian splatting of the Marschner-Lobb NRRD" --set scene.volume.file=ml.nrrd \
  --set "classification.opacity=[[0,0],[0.45,0],[1,0.5]]"
bound=1e-6
case_ranks=("${ranks[@]}")
preset=(levoy --set "reconstruction.sampling.pattern=CF")

# Early termination across bricks: the ranks chained front to back stop every ray where one
# process stops it, so the image is the same bits (max difference 0) and the records too.
term=(--set "scene.volume.file=ml.nrrd" --set "classification.opacity=[[0,0],[0.45,0],[1,1]]"
      --set "classification.surface.type=none" --set "reconstruction.termination=0.9")
"$dvrdiff" render levoy --set image.width=64 --set image.height=64 "${term[@]}" -o single.exr \
  --records single-rec.exr --stats > single.json
"$python" -c 'import json,sys; s=json.load(open("single.json")); sys.exit(0 if s["early_terminations"] > 100 else "too few rays terminate early")'
for n in "${ranks[@]}"; do
  "$mpiexec" -n "$n" "$dvrdiff" render levoy --set image.width=64 --set image.height=64 "${term[@]}" \
    --brick-termination across -o "t$n.exr" --records "t$n-rec.exr" --stats > "tstats$n.json"
  check "early termination across bricks" single.exr "t$n.exr" single-rec.exr "t$n-rec.exr" "tstats$n.json" "$n" 0
done
# The same for coherent projection front to back: its pixels continue from the ranks in front.
cp=(coherent-projection --set image.width=64 --set image.height=64 "${term[@]:0:4}"
    --set "reconstruction.termination=0.9" --set "color_lighting.direction=FB")
"$dvrdiff" render "${cp[@]}" -o single.exr --records single-rec.exr > /dev/null
n=${ranks[-1]}
"$mpiexec" -n "$n" "$dvrdiff" render "${cp[@]}" --brick-termination across -o "t$n.exr" --records "t$n-rec.exr" \
  --stats > "tstats$n.json"
check "coherent projection, early termination across bricks" single.exr "t$n.exr" single-rec.exr "t$n-rec.exr" \
  "tstats$n.json" "$n" 0

# More ranks than image rows: some ranks hold few pixels or none after the rounds.
thin=(levoy --set scene.volume.file=ml.nrrd --set image.width=16 --set image.height=3
      --set "classification.opacity=[[0,0],[0.45,0],[1,0.5]]" --set "classification.surface.type=none")
"$dvrdiff" render "${thin[@]}" -o thin1.exr > /dev/null
"$mpiexec" -n "${ranks[-1]}" "$dvrdiff" render "${thin[@]}" -o thin.exr --stats > thin.json
check "a 16 x 3 image" thin1.exr thin.exr single-rec.exr single-rec.exr thin.json "${ranks[-1]}"

# The records of all bricks meet on rank 0, and --max-memory holds for them there: a limit
# each rank's share fits in but the gathered frame does not ends the job, naming the flag.
if "$mpiexec" -n 2 "$dvrdiff" render levoy --set scene.volume.file=ml.nrrd --set image.width=64 \
     --set image.height=64 --set "classification.opacity=[[0,0],[0.45,0],[1,0.5]]" \
     --set "classification.surface.type=none" --records big-rec.exr --max-memory 8M -o big.exr > big.log 2>&1; then
  echo "records past --max-memory on rank 0 were accepted" >&2
  exit 1
fi
grep -q "gathered on rank 0.*raise --max-memory" big.log || { echo "the error does not say why:" >&2; cat big.log >&2; exit 1; }
[ ! -e big.exr ] && [ ! -e big-rec.exr ] || { echo "a refused render left an output" >&2; exit 1; }

# What bricks cannot render yet, or what cannot run on bricks, is refused under mpirun with
# exit 2, naming the key or flag, and writes nothing.
refused() {  # EXPECTED-TEXT ARGS...
  local want=$1
  shift
  if "$mpiexec" -n 2 "$dvrdiff" render "$@" -o refused.exr > refused.log 2>&1; then
    echo "render $* under mpirun was accepted" >&2
    exit 1
  fi
  grep -q -- "$want" refused.log || { echo "render $* under mpirun: not '$want':" >&2; cat refused.log >&2; exit 1; }
  [ ! -e refused.exr ] || { echo "a refused render left refused.exr" >&2; exit 1; }
}
refused "optical_model: MIP" levoy --set optical_model=MIP
refused "image.supersampling: 2" levoy --set image.supersampling=2
refused "color_lighting.opacity_precision: uint8 with independent bricks" levoy \
  --set color_lighting.opacity_precision=uint8
refused "--repeat 2 under mpirun" levoy --repeat 2
refused "--fit-tf range under mpirun" levoy --fit-tf range
refused "--brick-termination across: expected front-to-back" levoy \
  --set color_lighting.direction=BF --brick-termination across

# A rank that cannot read its brick ends the job: a file too short for its header's dims
# fails on the ranks whose bricks lie past its end, naming the file; nothing is written.
head -c 300000 ml.nrrd > short.nrrd
if "$mpiexec" -n 4 "$dvrdiff" render levoy --set scene.volume.file=short.nrrd -o bad.exr > bad.log 2>&1; then
  echo "a render over a truncated file succeeded" >&2
  exit 1
fi
grep -q "short.nrrd" bad.log || { echo "the error does not name the file:" >&2; cat bad.log >&2; exit 1; }
[ ! -e bad.exr ] || { echo "a failed render left bad.exr" >&2; exit 1; }
echo "ok"
