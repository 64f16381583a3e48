#!/usr/bin/env bash
# study accuracy over MPI ranks gives the rows one process gives: the same combinations,
# errors and NSD (the times, and so the Pareto marks, differ between any two runs), says
# which rank timed each row, and writes accuracy.csv only on rank 0.
# Usage: accuracy_ranks.sh DVRDIFF MPIEXEC PYTHON RANKS...
set -euo pipefail
dvrdiff=$1 mpiexec=$2 python=$3
shift 3
work=$(mktemp -d "${TMPDIR:-/tmp}/dvrdiff-mpi-accuracy-XXXXXX")
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cd "$work"
args=(levoy --vary reconstruction.sampling.step=2,1,0.5 --vary reconstruction.interpolation.filter=trilinear,catmull-rom
      --reference levoy --set reconstruction.sampling.step=0.125 --set image.width=48 --set image.height=48
      --repeats 1 --threads 1 --format json)
"$dvrdiff" study accuracy "${args[@]}" > single.json
for n in "$@"; do
  "$mpiexec" -n "$n" "$dvrdiff" study accuracy "${args[@]}" -o "out$n" > "ranks$n.json"
  "$python" - single.json "ranks$n.json" "$n" "out$n/accuracy.csv" <<'PY'
import csv, json, sys
single, dist, n = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
untimed = lambda j: [{k: v for k, v in r.items() if k not in ("render_ms", "total_ms", "pareto")} for r in j["rows"]]
assert untimed(single) == untimed(dist), "the rows differ from one process's"
ranks = dist["ranks"]
assert ranks["timed_on"] == n - 1, ranks
used = set(ranks["rank_of_row"])
assert 0 not in used and used == set(range(1, min(n, len(dist["rows"]) + 1))), ranks
rows = list(csv.DictReader(open(sys.argv[4])))
assert [r["label"] for r in rows] == [r["label"] for r in dist["rows"]], "accuracy.csv rows"
PY
done
echo "study accuracy: the same rows on 1 and $* ranks"
