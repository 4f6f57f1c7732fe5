#!/usr/bin/env bash
# Installs what tentacles needs to build and test, from Debian 12 packages only. Runs apt as root or through sudo.
# That includes Debian's ROS 1 packages (ros-core-dev and the message packages) for the ROS node and its
# integration test; --no-ros leaves them out (then build with scripts/build.sh -DTENTACLES_BUILD_ROS=OFF).
# --fuzz adds clang 14 and its sanitizer runtimes, for libFuzzer (scripts/fuzz.sh).
set -euo pipefail
ros=1
fuzz=0
for option in "$@"; do
  case "$option" in
    --no-ros) ros=0 ;;
    --fuzz) fuzz=1 ;;
    *) echo "install-deps: unknown option $option (known: --no-ros, --fuzz)" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake pkg-config git
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libfmt-dev libspdlog-dev libtbb-dev
  libcairo2-dev libpng-dev fonts-dejavu-core
)
if ((ros)); then
  # The nodes' headers and libraries. ros-core-dev only recommends the Python message modules, which
  # --no-install-recommends leaves out: they are listed below.
  packages+=(ros-core-dev libnav-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev libtf2-ros-dev
             libdiagnostic-msgs-dev libros-rosgraph-msgs-dev)
  # What the integration tests (ros/test/*.py, through rosharness.py) import and run: rospy, rosgraph,
  # roscore and roslaunch, and the messages geometry_msgs, nav_msgs, std_msgs, rosgraph_msgs, diagnostic_msgs.
  # rosharness.py fails a test, naming the module, when one is missing.
  packages+=(python3 python3-rospy python3-rosgraph python3-roslaunch python3-rostopic python3-rosgraph-msgs
             python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-diagnostic-msgs)
  # Issue 14 point 4: move_base's action (the node's server, the tests' Python client), laser scans, the bag a
  # launch records (rosbag, and python3-rosbag that reads it back) and Rviz under a virtual X server (xvfb-run,
  # xauth), whose window the test saves with xwd (x11-apps).
  packages+=(libactionlib-dev libactionlib-msgs-dev libmove-base-msgs-dev libsensor-msgs-dev
             python3-actionlib python3-actionlib-msgs python3-move-base-msgs python3-sensor-msgs
             python3-visualization-msgs python3-rosbag rviz xvfb xauth x11-apps)
fi

if ((fuzz)); then
  packages+=(clang-14 libclang-rt-14-dev)
fi

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo=()
if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
echo "install-deps: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
