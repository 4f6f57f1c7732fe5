#!/usr/bin/env bash
# scripts/ctest.sh, the test runner of scripts/test.sh and .ci/run, against two small CTest projects: one whose
# tests skip in each way CTest knows (SKIP_RETURN_CODE, SKIP_REGULAR_EXPRESSION as gtest_discover_tests sets it
# for GTEST_SKIP, DISABLED as it sets it for DISABLED_ tests), in both of its runs (the `ros` label and the
# rest), must fail and name each; one whose tests all pass must say "skipped: none" and succeed.
set -euo pipefail
source_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "ctest_skip_test: FAILED: $*"; exit 1; }

mkdir "$work/skips" "$work/clean"
cat >"$work/skips/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(skips NONE)
enable_testing()
add_test(NAME passes COMMAND true)
add_test(NAME skip_return_code COMMAND sh -c "exit 77")
set_tests_properties(skip_return_code PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME gtest_skip COMMAND sh -c "echo '[  SKIPPED ] Suite.test'")
set_tests_properties(gtest_skip PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
add_test(NAME DISABLED_test COMMAND true)
set_tests_properties(DISABLED_test PROPERTIES DISABLED TRUE)
add_test(NAME ros_skip COMMAND sh -c "exit 77")
set_tests_properties(ros_skip PROPERTIES SKIP_RETURN_CODE 77 LABELS ros)
CMAKE
cat >"$work/clean/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(clean NONE)
enable_testing()
add_test(NAME passes COMMAND true)
add_test(NAME ros_passes COMMAND true)
set_tests_properties(ros_passes PROPERTIES LABELS ros)
CMAKE

cmake -S "$work/skips" -B "$work/skips/build" >/dev/null
if "$source_dir/scripts/ctest.sh" "$work/skips/build" 60 >"$work/skips.log" 2>&1; then
  cat "$work/skips.log"
  fail "scripts/ctest.sh exited 0 although four tests skipped"
fi
for expected in "skipped: 4 tests did not run:" "  skip_return_code (SKIP_RETURN_CODE=77)" \
                "  gtest_skip (SKIP_REGULAR_EXPRESSION_MATCHED)" "  DISABLED_test (disabled)" \
                "  ros_skip (SKIP_RETURN_CODE=77)" "ctest.sh: FAILED: 4 tests of $work/skips/build did not run (no test may skip)"; do
  grep -qxF -- "$expected" "$work/skips.log" || { cat "$work/skips.log"; fail "no line \"$expected\""; }
done
grep -q "passes (" "$work/skips.log" && fail "a test that ran is listed as skipped"

cmake -S "$work/clean" -B "$work/clean/build" >/dev/null
"$source_dir/scripts/ctest.sh" "$work/clean/build" 60 >"$work/clean.log" 2>&1 ||
  { cat "$work/clean.log"; fail "scripts/ctest.sh failed on tests that all pass"; }
[[ $(tail -n 1 "$work/clean.log") == "skipped: none" ]] || { cat "$work/clean.log"; fail "the last line is not \"skipped: none\""; }
echo "ctest_skip_test: passed"
