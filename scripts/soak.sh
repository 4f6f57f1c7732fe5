#!/usr/bin/env bash
# The ROS soak run (ros/test/soak.py): tentacles_planner and tentacles_sim drive seeded random goals in the corridor
# and in an MRPB office (../shared/benchmarks/mrpb/office02), each for HOURS of robot time (default 1), the
# simulation 4 times faster than real time. It prints, per map, the goals reached and not reached (with the
# reasons), collisions, missed deadlines, the planner's longest cmd_vel gap and its memory growth, and fails when
# any bound of ros/test/soak.py is broken. Builds first (BUILD_DIR, default build). Other options go to soak.py:
#
#   scripts/soak.sh --hours 1
#   scripts/soak.sh --hours 0.25 --maps office02 --seed 7 --time-scale 2
set -euo pipefail
cd "$(dirname "$0")/.."
hours=1
args=()
while (($#)); do
  case "$1" in
    --hours) hours=${2:?--hours needs a number}; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done
build_dir=${BUILD_DIR:-build}
scripts/build.sh
exec /usr/bin/python3 ros/test/soak.py --devel "$build_dir/ros/devel" --package ros --hours "$hours" "${args[@]}"
