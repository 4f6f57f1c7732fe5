#!/usr/bin/env bash
# The project's main job on its built-in default: installs the dependencies, builds, and runs the thesis's chapter 6
# experiment (tentacles demo): one seeded random map, speed sets 0, 4 and 8, both methods, planned once and driven.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/apps/tentacles demo --out "${1:-out/demo}"
