#!/usr/bin/env bash
# The project's test command: installs the dependencies, builds, and runs every test with CTest
# (scripts/ctest.sh). The README gives it, and .ci/run calls it. It ends with the list of skipped tests
# ("skipped: none"), and fails if any test failed or did not run. --no-ros installs and builds without ROS.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh "$@"
build_options=()
for option in "$@"; do
  if [[ $option == --no-ros ]]; then build_options+=(-DTENTACLES_BUILD_ROS=OFF); fi
done
scripts/build.sh "${build_options[@]}"
scripts/ctest.sh "${BUILD_DIR:-build}" 600
