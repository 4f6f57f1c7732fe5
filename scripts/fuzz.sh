#!/usr/bin/env bash
# Fuzzes the project with libFuzzer (Debian's clang 14 and libclang-rt-14-dev): builds every target in fuzz/ under
# AddressSanitizer and UBSan in build-fuzz/, then runs each for SECONDS (default 60) on a scratch copy of its seed
# corpus, JOBS (default 2) targets at once. Any crash, hang over 10 s, leak, sanitizer report or memory use over
# 2 GiB fails; the input that did it is kept in build-fuzz/findings/<target>/ (add it to
# fuzz/regressions/<target>/ once it is fixed).
#
#   scripts/fuzz.sh                        # every target, 60 s each
#   scripts/fuzz.sh --time 600 map_yaml    # one target for ten minutes
#   scripts/fuzz.sh --list
#   scripts/fuzz.sh --build-only           # only build them (.ci/run does, in the background)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60
targets=()
list=0
build_only=0
while (($#)); do
  case "$1" in
    --time) seconds=${2:?--time needs a number of seconds}; shift 2 ;;
    --list) list=1; shift ;;
    --build-only) build_only=1; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]] || { echo "fuzz.sh: --time = $seconds: must be a whole number >= 1" >&2; exit 2; }
all=()
for dir in fuzz/corpus/*/; do [[ -d "$dir" ]] && all+=("$(basename "$dir")"); done
((${#all[@]})) || { echo "fuzz.sh: no fuzz targets in fuzz/corpus/" >&2; exit 1; }
if ((list)); then printf '%s\n' "${all[@]}"; exit 0; fi
((${#targets[@]})) || targets=("${all[@]}")
for target in "${targets[@]}"; do
  [[ -d "fuzz/corpus/$target" ]] || { echo "fuzz.sh: unknown target $target (known: ${all[*]})" >&2; exit 2; }
done

scripts/install-deps.sh --fuzz
build_dir=${BUILD_DIR:-build-fuzz}
# -O1 -g1: libFuzzer's documented build (-g -O1), with line tables only, which is all a report needs.
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DTENTACLES_BUILD_FUZZERS=ON -DTENTACLES_BUILD_BENCHMARKS=OFF >"$build_dir.configure.log" 2>&1 ||
  { cat "$build_dir.configure.log"; exit 1; }
cmake --build "$build_dir" -j "${JOBS:-2}" --target fuzzers
((build_only)) && exit 0

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:allocator_may_return_null=1
export LSAN_OPTIONS=suppressions=$PWD/.ci/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# One target: its verdict in $findings.status, so that targets can run side by side.
fuzz_one() {
  local target=$1 scratch findings dictionary=()
  scratch=$(mktemp -d)
  findings="$build_dir/findings/$target"
  mkdir -p "$findings"
  [[ -f "fuzz/$target.dict" ]] && dictionary=(-dict="fuzz/$target.dict")
  if "$build_dir/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" "${dictionary[@]}" \
      "$scratch" "fuzz/corpus/$target" >"$findings.log" 2>&1; then
    echo "== fuzz $target for ${seconds} s: no finding"
    grep -E '^stat::number_of_executed_units|^#[0-9]+ *DONE' "$findings.log" | tail -n 2 || true
    echo ok >"$findings.status"
  else
    echo "fuzz.sh: $target FAILED; the input is in $findings/, the log in $findings.log:" >&2
    grep -E 'ERROR|SUMMARY|Test unit written|runtime error' "$findings.log" | head -n 20 >&2 || true
    echo failed >"$findings.status"
  fi
  rm -rf "$scratch"
}

# Each libFuzzer process uses one core: run as many targets at once as there are jobs.
jobs=${JOBS:-2}
running=0
for target in "${targets[@]}"; do
  rm -f "$build_dir/findings/$target.status"
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
  fuzz_one "$target" &
  running=$((running + 1))
done
wait
failed=()
for target in "${targets[@]}"; do
  [[ "$(cat "$build_dir/findings/$target.status" 2>/dev/null)" == ok ]] || failed+=("$target")
done
if ((${#failed[@]})); then
  echo "fuzz.sh: ${#failed[@]} of ${#targets[@]} targets failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each: no finding"
