#!/usr/bin/env bash
# Runs every test of a build with CTest (scripts/test.sh and .ci/run call it) and ends with the tests that did
# not run, read from CTest's own record (its JUnit output): "skipped: none", or each one with CTest's reason and
# a non-zero exit. No test may skip. CTest does not count a skipped test as failed ("100% tests passed"), and a
# test can skip in three ways: SKIP_RETURN_CODE, SKIP_REGULAR_EXPRESSION (gtest_discover_tests sets one for
# GTEST_SKIP's "[  SKIPPED ]" on every gtest) and DISABLED (gtest_discover_tests sets it for DISABLED_ tests).
#
# Usage: scripts/ctest.sh [BUILD_DIR [TIMEOUT [CTEST_OPTIONS...]]]   (defaults: build, 600 s per test; the
# options, e.g. -R RosFault, go to both CTest runs)
set -uo pipefail
build_dir=$(cd "${1:-build}" && pwd) || exit 2
timeout=${2:-600}
shift $(($# < 2 ? $# : 2))
record=$build_dir/Testing/junit
mkdir -p "$record"
rm -f "$record"/*.xml

cached() { grep -q "^$1:BOOL=ON$" "$build_dir/CMakeCache.txt"; }
# A build that has the ROS nodes and the tests must run its ROS tests: none registered is an error (unless
# the options select some tests).
ros_tests=ignore
if (($# == 0)) && cached TENTACLES_BUILD_ROS && cached TENTACLES_BUILD_APPS && cached TENTACLES_BUILD_TESTS; then
  ros_tests=error
fi

failed=0
# Everything but the ROS integration tests, then those: they drive real processes in real time on a shared
# machine, so a run that misses a deadline once is tried a second time (a broken node fails both).
ctest --test-dir "$build_dir" --output-on-failure -j 2 --timeout "$timeout" -LE ros \
  --output-junit "$record/core.xml" "$@" || failed=1
ctest --test-dir "$build_dir" --output-on-failure -j 2 --timeout "$timeout" -L ros --repeat until-pass:2 \
  --no-tests="$ros_tests" --output-junit "$record/ros.xml" "$@" || failed=1

# CTest writes one <testcase ... status="run|fail|notrun|disabled"> per test, a skipped one followed by
# <skipped message="why"/>.
not_run=()
for xml in "$record"/*.xml; do
  [[ -f $xml ]] || continue
  while IFS= read -r line; do not_run+=("$line"); done < <(awk '
    function attribute(text, key) {
      if (!match(text, key "=\"[^\"]*\"")) return ""
      text = substr(text, RSTART + length(key) + 2, RLENGTH - length(key) - 3)
      gsub(/&lt;/, "<", text); gsub(/&gt;/, ">", text); gsub(/&quot;/, "\"", text); gsub(/&amp;/, "\\&", text)
      return text
    }
    /<testcase / {
      status = attribute($0, "status")
      name = (status == "notrun" || status == "disabled") ? attribute($0, "name") : ""
      why = status
      next
    }
    name != "" && /<skipped / { why = attribute($0, "message") }
    name != "" && /<\/testcase>/ { print name " (" why ")"; name = "" }
  ' "$xml")
done

if ((${#not_run[@]} == 0)); then
  echo "skipped: none"
else
  echo "skipped: ${#not_run[@]} tests did not run:"
  printf '  %s\n' "${not_run[@]}"
fi
((failed)) && echo "ctest.sh: FAILED: tests of $build_dir failed (CTest's list above)"
((${#not_run[@]})) && echo "ctest.sh: FAILED: ${#not_run[@]} tests of $build_dir did not run (no test may skip)"
((failed || ${#not_run[@]})) && exit 1
exit 0
