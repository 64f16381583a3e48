#!/usr/bin/env bash
# Configures and builds build-bench/ (Release, benchmarks on, tests off), then runs every
# benchmark executable with repetitions and aggregates only, one JSON file per executable.
# Usage: scripts/bench.sh OUT_DIR [REPETITIONS]   (default 5; the frame benchmarks of
# scaling_bench and splat_bench's 256^3 cases take minutes per repetition)
# BENCH_ONLY="kernels_bench engines_bench" runs a subset; BENCH_FILTER is passed as
# --benchmark_filter. The load average before and after each executable goes to OUT_DIR/load.txt.
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: scripts/bench.sh OUT_DIR [REPETITIONS]" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(mkdir -p "$1" && cd "$1" && pwd)
reps=${2:-5}
cd "$root"
cmake -S . -B build-bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DDVRDIFF_BUILD_BENCH=ON \
  -DDVRDIFF_BUILD_TESTS=OFF >/dev/null
ninja -C build-bench -j"$(nproc)"
benches=${BENCH_ONLY:-"kernels_bench empty_space_bench render_bench splat_bench engines_bench scaling_bench"}
filter=()
[ -n "${BENCH_FILTER:-}" ] && filter=(--benchmark_filter="$BENCH_FILTER")
for b in $benches; do
  echo "$b: $(date -u +%FT%TZ) before: $(uptime)" >>"$out/load.txt"
  "build-bench/bench/$b" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/$b.json" --benchmark_out_format=json "${filter[@]}"
  echo "$b: $(date -u +%FT%TZ) after: $(uptime)" >>"$out/load.txt"
done
echo "scripts/bench.sh: results in $out" >&2
