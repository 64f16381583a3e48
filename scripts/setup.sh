#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install the packages, build Release, install the
# Python module for /usr/bin/python3, and run the main job on the built-in default
# (scripts/demo.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
scripts/install-python.sh
scripts/demo.sh
