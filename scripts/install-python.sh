#!/usr/bin/env bash
# Installs the Python package dvrdiff of the Release build (build/) for Debian's
# /usr/bin/python3, into /usr/local/lib/python3.X/dist-packages/dvrdiff (a PREFIX argument
# changes /usr/local), so that `python3 -c "import dvrdiff"` works in any directory.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${1:-/usr/local}
if [ ! -f build/python/dvrdiff/__init__.py ]; then
  echo "install-python: build/ has no Python module (scripts/build.sh release builds it)" >&2
  exit 3
fi
sudo=""
[ "$(id -u)" -eq 0 ] || [ -w "$prefix" ] || sudo="sudo"
$sudo cmake --install build --component python --prefix "$prefix"
