#!/usr/bin/env bash
# Installs the Debian 12 packages that dvrdiff builds, tests and benchmarks with.
# Usage: scripts/install-deps.sh [--fuzz]
#   --fuzz  also clang 14 with its sanitizer and libFuzzer runtimes, which only
#           scripts/fuzz.sh uses (about 500 MB; the build and the tests do not need them)
set -euo pipefail
fuzz=0
case "${1:-}" in
  --fuzz) fuzz=1 ;;
  "") ;;
  *) echo "usage: scripts/install-deps.sh [--fuzz]" >&2; exit 2 ;;
esac
packages=(
  build-essential cmake ninja-build pkg-config git
  libglm-dev libembree-dev libopenexr-dev libtbb-dev libcli11-dev nlohmann-json3-dev
  libpng-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev
  libvolpack1-dev teem-apps libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-numpy python3-pytest
  jupyter-nbconvert python3-ipykernel python3-matplotlib python3-pil
  python3-nibabel python3-vtk9
  chromium xvfb xauth
)
[ $fuzz -eq 1 ] && packages+=(clang-14 libclang-rt-14-dev llvm-14)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
