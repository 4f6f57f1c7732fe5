#!/usr/bin/env bash
# The project's test command: installs the dependencies, builds, and runs every test with CTest.
# The README gives it, and .ci/run calls it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh "$@"
scripts/build.sh
# Everything but the ROS integration tests, then those: they drive real processes in real time on a shared
# machine, so a run that misses a deadline once is tried a second time (a broken node fails both).
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j 2 --timeout 600 -LE ros
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j 2 --timeout 600 -L ros --repeat until-pass:2 \
  --no-tests=ignore
