#!/usr/bin/env bash
# The project's test command: installs the dependencies, builds, and runs every test with CTest.
# The README gives it, and .ci/run calls it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh "$@"
scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j 2 --timeout 600
