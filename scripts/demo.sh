#!/usr/bin/env bash
# The project's main job on its built-in default: installs the dependencies, builds, and draws the modified
# tentacle pattern of speed set 4 after tentacle 0, compared with the classic one (thesis Fig. 4.5).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${1:-out}
mkdir -p "$out"
build/apps/tentacles pattern --speed-set 4 --previous 0 --compare --output "$out/pattern-set4.png"
build/apps/tentacles pattern --speed-set 4 --previous 0 --output "$out/pattern-set4.json"
echo "demo: pictures and data are in $out/"
