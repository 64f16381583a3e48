#!/usr/bin/env bash
# Frame times of dvrdiff's engines beside the peer renderers VolPack (vp_render) and VTK's
# fixed-point CPU ray caster, from one run, on Debian's MRI head brainsmall (128x128x84 u8):
# front (rx 0, ry 0) and oblique (rx 20, ry 30) views, unlit, white, opacity
# 0:0,40:0,100:0.05,255:0.2 per voxel length. Prints a markdown table on stdout (progress
# on stderr). See docs/peers-bench.md.
#
# Usage: bench/peers.sh [> table.md]
# Environment:
#   DVRDIFF=path     the dvrdiff executable (default: build/cli/dvrdiff of this checkout;
#                    scripts/build.sh release builds it)
#   PEERS=dir        the peers folder (default: $(dirname $0)/../../shared/peers); only read,
#                    what is needed is copied to a temporary directory
#   SIZES="256 512"  image sides
#   REPS=5           timed dvrdiff processes per row (after one untimed warm-up round)
#   PEER_REPS=7      timed in-program repeats of vp_render and vtk_render.py
# Needs libvolpack1-dev (volpack.h, brainsmall.den). Without gcc the VolPack rows, without
# python3-vtk9, xvfb or xauth the VTK rows are left out, with a message naming the package.
# Exit codes: 0 ok (also with a peer column left out), 2 missing volpack header / data,
# dvrdiff or peers folder, 3 a render failed.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
PEERS=${PEERS:-$here/../../shared/peers}
DVRDIFF=${DVRDIFF:-$root/build/cli/dvrdiff}
SIZES=${SIZES:-"256 512"}
REPS=${REPS:-5}
PEER_REPS=${PEER_REPS:-7}
BRAIN=/usr/share/doc/libvolpack1-dev/examples/brainsmall.den
DIMS=(128 128 84)                       # brainsmall; `dvrdiff info $BRAIN`
TF="0:0,40:0,100:0.05,255:0.2"          # the peers' syntax
OPACITY='[[0,0],[40,0],[100,0.05],[255,0.2]]'
WHITE='[[0,1,1,1]]'
WHITE_AS='[[0,0,0,0],[40,0,0,0],[100,0.05,0.05,0.05],[255,0.2,0.2,0.2]]'  # AS: alpha x white
VIEWS="front:0:0 oblique:20:30"          # name:rx:ry, p_eye = Rx(rx) Ry(ry) p_obj
PY=/usr/bin/python3                      # Debian's python, the one with the vtk module
XVFB=(xvfb-run -a -s "-screen 0 1280x1024x24")

say() { echo "peers.sh: $*" >&2; }
die() { say "$2"; exit "$1"; }

# ---- prerequisites ---------------------------------------------------------------------
[ -f /usr/include/volpack.h ] ||
  die 2 "no /usr/include/volpack.h: VolPack is the reference here; apt-get install -y libvolpack1-dev"
[ -f "$BRAIN" ] || die 2 "no $BRAIN (the data set): apt-get install -y libvolpack1-dev"
[ -x "$DVRDIFF" ] || die 2 "no dvrdiff executable at $DVRDIFF: build it (scripts/build.sh release) or set DVRDIFF=path"
for f in volpack/vp_render.c vtk/vtk_render.py gen_data.py; do
  [ -f "$PEERS/$f" ] || die 2 "no $PEERS/$f: set PEERS to the peers folder (shared/peers)"
done

have_vp=1 have_vtk=1
command -v gcc >/dev/null || { have_vp=0; say "no gcc, VolPack column left out: apt-get install -y gcc"; }
if [ ! -x "$PY" ] || ! "$PY" -c 'import vtk' 2>/dev/null; then
  have_vtk=0; say "no vtk module for $PY, VTK column left out: apt-get install -y python3-vtk9"
fi
command -v xvfb-run >/dev/null || { have_vtk=0; say "no xvfb-run, VTK column left out: apt-get install -y xvfb"; }
command -v xauth >/dev/null || { have_vtk=0; say "no xauth (xvfb-run needs it), VTK column left out: apt-get install -y xauth"; }

tmp=$(mktemp -d -t dvrdiff-peers.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM
mkdir -p "$tmp/peers"
# a private copy, so that a rebuild of build/ during the run cannot mix two versions
# (the executable links only system libraries)
built=$(date -u -r "$DVRDIFF" '+%Y-%m-%d %H:%M UTC')
cp "$DVRDIFF" "$tmp/dvrdiff"
DVRDIFF=$tmp/dvrdiff
cp "$PEERS/volpack/vp_render.c" "$PEERS/vtk/vtk_render.py" "$PEERS/gen_data.py" "$tmp/peers/"
if [ "$have_vp" = 1 ]; then
  gcc -O2 -o "$tmp/peers/vp_render" "$tmp/peers/vp_render.c" -lvolpack -lm 2>"$tmp/gcc.err" ||
    { cat "$tmp/gcc.err" >&2; die 2 "building vp_render failed (libvolpack1-dev installed?)"; }
fi
if [ "$have_vtk" = 1 ]; then          # VTK reads the headerless raw file
  "$PY" "$tmp/peers/gen_data.py" "$tmp/data" --only brainsmall >/dev/null
fi

# ---- helpers ---------------------------------------------------------------------------
median() { tr ' ' '\n' | grep . | sort -g | awk '{v[NR]=$1} END{if(NR==0){print "-"; exit}
  if(NR%2) print v[(NR+1)/2]; else print (v[NR/2]+v[NR/2+1])/2}'; }
fmt() { awk -v x="$1" 'BEGIN{if(x=="-"||x==""||x==0){print "-"} else if(x>=100) printf "%.0f\n", x;
  else if(x>=10) printf "%.1f\n", x; else printf "%.2f\n", x}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{if(a=="-"||b=="-"||b==0){print "-"} else {r=a/b;
  if(r>=100) printf "%.0f×\n", r; else if(r>=10) printf "%.1f×\n", r; else printf "%.2f×\n", r}}'; }
rate() { awk -v n="$1" -v ms="$2" 'BEGIN{if(n=="-"||ms=="-"||n==0){print "-"} else printf "%.3g\n", n/(ms*1e3)}'; }
field() { sed -n "s/.* $2=\([^ ]*\).*/\1/p" <<<"$1" | head -1; }          # RESULT line, key
jfield() { sed -n "s/.*\"$2\":\([^,}]*\).*/\1/p" <<<"$1"; }              # stats JSON, key
mean2() { awk -v a="$1" -v b="$2" 'BEGIN{if(a=="-"||b=="-") print "-"; else print (a+b)/2}'; }

# The view of the peers' common geometry (shared/peers/README.md) in dvrdiff's bbox units
# (world = centre + (p - 0.5) x longest edge; the edge is 127 voxels): the eye-space origin
# at voxel (nx/2, ny/2, nz/2), a window of max(nx,ny,nz) voxels, image right / up = rows 1
# and 2 of Rx(rx) Ry(ry), the viewer along row 3, and VolPack's pixel centres (column c at
# -maxN/2 + c maxN/W: half a pixel left of and below dvrdiff's c + 0.5).
view_sets() {  # rx ry size -> --set arguments, one per line
  awk -v rx="$1" -v ry="$2" -v W="$3" -v nx="${DIMS[0]}" -v ny="${DIMS[1]}" -v nz="${DIMS[2]}" 'BEGIN{
    pi = atan2(0, -1); a = rx * pi / 180; b = ry * pi / 180
    cx = cos(a); sx = sin(a); cy = cos(b); sy = sin(b)
    r[0] = cy;       r[1] = 0;  r[2] = sy          # image right
    u[0] = sx * sy;  u[1] = cx; u[2] = -sx * cy    # image up
    k[0] = -cx * sy; k[1] = sx; k[2] = cx * cy     # towards the viewer
    n[0] = nx; n[1] = ny; n[2] = nz
    m = nx; if (ny > m) m = ny; if (nz > m) m = nz
    L = m - 1; h = 0.5 * m / W
    for (i = 0; i < 3; i++) { l[i] = 0.5 + (0.5 - h * r[i] - h * u[i]) / L; e[i] = l[i] + 4 * k[i] }
    printf "--set\nview.units=bbox\n--set\nview.projection=parallel\n"
    printf "--set\nview.look_at=[%.9f,%.9f,%.9f]\n", l[0], l[1], l[2]
    printf "--set\nview.eye=[%.9f,%.9f,%.9f]\n", e[0], e[1], e[2]
    printf "--set\nview.up=[%.9f,%.9f,%.9f]\n", u[0], u[1], u[2]
    printf "--set\nview.parallel_extent=%.9f\n", m / L }'
}

# Our rows: name|preset|threads|label; their --set items are in row_sets.
ROWS=(
  "rc|levoy|1|ray caster (levoy, no surface, REG 1, term. 0.95)"
  "rc2|levoy|2|ray caster (levoy, no surface, REG 1, term. 0.95)"
  "rcw|levoy|1|ray caster (levoy, no surface, REG 1, term. 0.95), second frame (--repeat 2)"
  "iso|levoy|1|ray caster (levoy as shipped: ISO surface, term. 1)"
  "isow|levoy|1|ray caster (levoy as shipped: ISO surface, term. 1), second frame (--repeat 2)"
  "rec|levoy|1|ray caster (levoy, no surface, REG 1, term. 0.95) + --records"
  "cp|coherent-projection|1|coherent projection (BF, term. 1)"
  "splat|splatting|1|Gaussian splatting (FB, term. 0.95)"
)
row_sets() {  # row -> --set arguments beyond the common ones, one per line
  case $1 in
    rc|rc2|rcw|rec) printf '%s\n' --set classification.surface.type=none \
                  --set reconstruction.sampling.pattern=REG --set reconstruction.sampling.step=1 \
                  --set reconstruction.termination=0.95 --set "classification.color=$WHITE" ;;
    iso|isow|cp) printf '%s\n' --set "classification.color=$WHITE" ;;
    splat) printf '%s\n' --set reconstruction.termination=0.95 --set "classification.color=$WHITE_AS" ;;
  esac
}

# one dvrdiff process; prints "STATS_JSON WALL_MS"
run_ours() {  # row preset threads size view-args-file
  local row=$1 preset=$2 threads=$3 size=$4 vfile=$5 t0 t1 out extra=() sets=()
  mapfile -t sets < <(row_sets "$row"; cat "$vfile")
  [ "$row" = rec ] && extra=(--records "$tmp/records.exr")
  # a second frame in one process: the Renderer reuses what the first built
  case $row in rcw|isow) extra=(--repeat 2) ;; esac
  t0=$(date +%s%N)
  out=$("$DVRDIFF" render "$preset" --set "scene.volume={\"file\":\"$BRAIN\"}" \
        --set "image.width=$size" --set "image.height=$size" \
        --set "classification.opacity=$OPACITY" "${sets[@]}" \
        -o "$tmp/img.exr" "${extra[@]}" --threads "$threads" --stats 2>"$tmp/dvrdiff.err") ||
    { cat "$tmp/dvrdiff.err" >&2; die 3 "dvrdiff render $preset ($row, $size) failed"; }
  t1=$(date +%s%N)
  echo "$out $(( (t1 - t0) / 1000 ))"
}

vp_run() {  # size rx ry label -> RESULT lines (raw, octree, classified)
  "$tmp/peers/vp_render" -i "$BRAIN" -tf "$TF" -rx "$2" -ry "$3" -size "$1" "$1" -mode all \
      -reps "$PEER_REPS" -label "$4" -o "$tmp/vp" 2>"$tmp/vp.err" ||
    { cat "$tmp/vp.err" >&2; die 3 "vp_render failed"; }
}

# ---- measure ---------------------------------------------------------------------------
declare -A R            # results by "key|size|view"
load_before=$(uptime | sed "s/^ *//")
started=$(date -u '+%Y-%m-%d %H:%M UTC')
say "load before: $load_before"
for size in $SIZES; do
  for v in $VIEWS; do
    IFS=: read -r vn rx ry <<<"$v"
    c="$size|$vn"
    say "== $size² $vn ($(uptime | sed 's/.*load/load/'))"
    view_sets "$rx" "$ry" "$size" >"$tmp/view.args"
    if [ "$have_vp" = 1 ]; then
      out=$(vp_run "$size" "$rx" "$ry" "$size/$vn/before")
      R[vpraw_b|$c]=$(field "$(grep 'mode=raw' <<<"$out")" median_ms)
      R[vpcls_b|$c]=$(field "$(grep 'mode=classified' <<<"$out")" median_ms)
      R[vpcls_prep|$c]=$(field "$(grep 'mode=classified' <<<"$out")" prep_ms)
      R[vpraw_prep|$c]=$(field "$(grep 'mode=raw' <<<"$out")" prep_ms)
    fi
    if [ "$have_vtk" = 1 ]; then
      if out=$("${XVFB[@]}" "$PY" "$tmp/peers/vtk_render.py" --raw "$tmp/data/brainsmall.raw" \
               --dims "${DIMS[@]}" --tf "$TF" --rx "$rx" --ry "$ry" --size "$size" "$size" \
               --step 1 --threads 1 --reps "$PEER_REPS" --label "$size/$vn" 2>"$tmp/vtk.err" |
               grep '^RESULT'); then
        R[vtk|$c]=$(field "$out" median_ms)
        R[vtk_setup|$c]=$(field "$out" setup_ms)
      else
        tail -n 5 "$tmp/vtk.err" >&2; say "vtk_render.py failed for $size² $vn: VTK cell left empty"
      fi
    fi
    # ours: round 0 is an untimed warm-up, rounds 1..REPS are timed; rows in turn each round
    for ((rep = 0; rep <= REPS; rep++)); do
      for rowdef in "${ROWS[@]}"; do
        IFS='|' read -r row preset threads _ <<<"$rowdef"
        line=$(run_ours "$row" "$preset" "$threads" "$size" "$tmp/view.args")
        [ "$rep" = 0 ] && continue
        json=${line% *}
        case $row in  # the second frame's render_ms for --repeat rows
          rcw|isow) ms=$(sed -n 's/.*"repeat_render_ms":\[[^,]*,\([^]]*\)\].*/\1/p' <<<"$json") ;;
          *) ms=$(jfield "$json" render_ms) ;;
        esac
        R[ms_$row|$c]+=" $ms"
        R[setup_$row|$c]+=" $(jfield "$json" setup_ms)"
        R[wall_$row|$c]+=" $(awk -v us="${line##* }" 'BEGIN{print us / 1000}')"
        R[rays_$row|$c]=$(jfield "$json" rays)
        R[samples_$row|$c]=$(jfield "$json" samples)
      done
    done
    if [ "$have_vp" = 1 ]; then
      out=$(vp_run "$size" "$rx" "$ry" "$size/$vn/after")
      R[vpraw_a|$c]=$(field "$(grep 'mode=raw' <<<"$out")" median_ms)
      R[vpcls_a|$c]=$(field "$(grep 'mode=classified' <<<"$out")" median_ms)
    fi
  done
done
load_after=$(uptime | sed "s/^ *//")
say "load after: $load_after"

# ---- table -----------------------------------------------------------------------------
rev=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo "?")
git -C "$root" diff --quiet HEAD -- 2>/dev/null || rev="$rev + uncommitted changes"
echo "brainsmall (128×128×84 u8), unlit, white, opacity \`$TF\` per voxel length;" \
     "front = rx 0 ry 0, oblique = rx 20 ry 30. $started, $(nproc) cores," \
     "$("$DVRDIFF" --version) (executable built $built; checkout $rev), REPS=$REPS dvrdiff processes per row, PEER_REPS=$PEER_REPS."
echo
echo "- load before: \`$load_before\`"
echo "- load after: \`$load_after\`"
echo
echo "| engine | size | view | threads | median ms | setup / prep ms | process ms | M rays/s | M samples/s | ÷ vp_render raw | ÷ VTK |"
echo "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for size in $SIZES; do
  for v in $VIEWS; do
    IFS=: read -r vn _ _ <<<"$v"
    c="$size|$vn"
    vpraw=$(mean2 "${R[vpraw_b|$c]:--}" "${R[vpraw_a|$c]:--}")
    vtk=${R[vtk|$c]:--}
    if [ "$have_vp" = 1 ]; then
      echo "| vp_render raw (before / after) | $size² | $vn | 1 | $(fmt "${R[vpraw_b|$c]}") / $(fmt "${R[vpraw_a|$c]}") | $(fmt "${R[vpraw_prep|$c]}") | - | - | - | 1 | $(ratio "$vpraw" "$vtk") |"
      vpcls=$(mean2 "${R[vpcls_b|$c]}" "${R[vpcls_a|$c]}")
      echo "| vp_render classified (before / after) | $size² | $vn | 1 | $(fmt "${R[vpcls_b|$c]}") / $(fmt "${R[vpcls_a|$c]}") | $(fmt "${R[vpcls_prep|$c]}") | - | - | - | $(ratio "$vpcls" "$vpraw") | $(ratio "$vpcls" "$vtk") |"
    fi
    if [ "$have_vtk" = 1 ]; then
      echo "| VTK fixed-point ray caster | $size² | $vn | 1 | $(fmt "$vtk") | $(fmt "${R[vtk_setup|$c]:--}") | - | - | - | $(ratio "$vtk" "$vpraw") | 1 |"
    fi
    for rowdef in "${ROWS[@]}"; do
      IFS='|' read -r row preset threads label <<<"$rowdef"
      ms=$(median <<<"${R[ms_$row|$c]}")
      setup=$(median <<<"${R[setup_$row|$c]}")
      wall=$(median <<<"${R[wall_$row|$c]}")
      rays=-
      # the object-order engines count pixels as rays: no rays/s for them
      [ "$preset" = levoy ] && rays=$(rate "${R[rays_$row|$c]}" "$ms")
      echo "| $label | $size² | $vn | $threads | $(fmt "$ms") | $(fmt "$setup") | $(fmt "$wall") | $rays | $(rate "${R[samples_$row|$c]}" "$ms") | $(ratio "$ms" "$vpraw") | $(ratio "$ms" "$vtk") |"
    done
  done
done
[ "$have_vp" = 1 ] || { echo; echo "VolPack column left out (gcc missing)."; }
[ "$have_vtk" = 1 ] || { echo; echo "VTK column left out (python3-vtk9, xvfb or xauth missing)."; }
