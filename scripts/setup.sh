#!/usr/bin/env bash
# Installs every Debian package the stack needs (only what is missing) and builds the package with colcon.
# Idempotent: a second run installs nothing and rebuilds incrementally.
# Usage: scripts/setup.sh            (as root on Debian 12)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# A pyenv python3 may come first on PATH and lacks catkin_pkg: always use Debian's.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

packages=(
  build-essential cmake clang-format ccache
  catkin ros-core-dev libroscpp-dev librosbag-dev python3-rosbag libactionlib-dev
  libtf2-ros-dev libtf2-geometry-msgs-dev
  libstd-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libsensor-msgs-dev libvisualization-msgs-dev
  libactionlib-msgs-dev libmove-base-msgs-dev libros-rosgraph-msgs-dev
  libdiagnostic-updater-dev libdiagnostic-aggregator-dev libdiagnostic-aggregator-tools python3-diagnostic-msgs
  python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-sensor-msgs python3-visualization-msgs
  python3-actionlib-msgs python3-move-base-msgs python3-rosgraph-msgs
  python3-rostest librostest-dev rosbash python3-roslaunch python3-actionlib python3-tf2-ros
  libcv-bridge-dev libimage-transport-dev libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure rviz
  libopencv-dev libopencv-contrib-dev libompl-dev libfcl-dev libeigen3-dev libyaml-cpp-dev
  libgtest-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev libtbb-dev libhwy-dev
  libcairo2-dev  # marker_tool's PDF sheets
  colcon python3-colcon-ros python3-colcon-cmake python3-colcon-bash
  python3-matplotlib python3-numpy python3-yaml
  xvfb xauth libgl1-mesa-dri imagemagick x11-utils python3-pil
  parallel iproute2  # test_sharded_estimation (GNU parallel), test_two_hosts (ip netns)
  clang-14 libfuzzer-14-dev  # scripts/fuzz_parsers.sh
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  [ "$(id -u)" = 0 ] || { echo "setup: must run as root to install packages" >&2; exit 1; }
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} Debian packages present"
fi

# colcon works on a workspace whose src/ holds the package: keep it out of the source tree.
ws=${UAV_MDP_NAV_WS:-$here/.ws}
mkdir -p "$ws/src"
ln -sfn "$here" "$ws/src/uav_mdp_nav"
cd "$ws"
echo "setup: building in $ws"
# ccache keeps object files across rebuilds and across checkouts of the repository (paths below the checkout are
# hashed relative to it), so a second workspace or a re-run after a small change compiles only what changed.
export CCACHE_BASEDIR="$here"
mkdir -p "$ws/log"
# The install space holds copies, not symlinks into the build and source trees, so that everything run from it
# checks the install rules. A workspace built with --symlink-install would keep its symlinks (CMake's install finds
# each one "Up-to-date" through the link, and CATKIN_SYMLINK_INSTALL stays in the CMake cache): drop that install
# prefix once and turn the option off.
if [ -n "$(find "$ws/install/uav_mdp_nav" -type l -print -quit 2>/dev/null)" ]; then
  echo "setup: removing the symlinked install space $ws/install/uav_mdp_nav (built with --symlink-install)"
  rm -rf "$ws/install/uav_mdp_nav"
fi
if ! colcon build --base-paths src \
    --cmake-args -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCATKIN_SYMLINK_INSTALL=OFF \
    > "$ws/log/build_output.txt" 2>&1; then
  tail -n 60 "$ws/log/build_output.txt"
  echo "setup: build failed; full log in $ws/log/build_output.txt" >&2
  exit 1
fi
grep -E "warning:" "$ws/log/build_output.txt" | sort -u | head -n 20 || true
echo "setup: build done ($(grep -c 'warning:' "$ws/log/build_output.txt" || true) compiler warnings)"
