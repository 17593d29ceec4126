#!/usr/bin/env bash
# Generates ornithopter_msgs (msgs/) and tf2_msgs/msg/TFMessage (tests/docker/tf2_msgs) for
# rclpy with the rosidl generators of the ROS 2 Jazzy wheels (tests/requirements-rclpy.txt)
# installed in the venv VENV, and installs both into PREFIX (plain cmake, as colcon would
# drive it). Writes env.sh into PREFIX, which puts the venv and PREFIX on the paths rclpy reads.
#   tests/docker/build_interfaces.sh VENV PREFIX [MSGS_DIR]
# MSGS_DIR: the ornithopter_msgs package (default: this repository's msgs/).
# Used by tests/run_all.sh on the host and by docker/Dockerfile (CI image).
set -euo pipefail
venv=$(cd "$1" && pwd)
prefix=$2
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
build=$(mktemp -d "${TMPDIR:-/tmp}/ornithopter-interfaces.XXXXXX")
trap 'rm -rf "$build"' EXIT
mkdir -p "$prefix"
prefix=$(cd "$prefix" && pwd)
py=$(ls "$venv"/bin/python3)
pyver=$("$py" -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')

export PATH="$venv/bin:$PATH"
export AMENT_PREFIX_PATH="$prefix:$venv"
export CMAKE_PREFIX_PATH="$prefix:$venv"
export LD_LIBRARY_PATH="$prefix/lib:$venv/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
msgs_dir=${3:-$repo/msgs}
for pkg in "$msgs_dir" "$here/tf2_msgs"; do
  name=$(basename "$pkg")
  echo "generating $(sed -n 's:.*<name>\(.*\)</name>.*:\1:p' "$pkg/package.xml") in $prefix"
  # CMAKE_PROJECT_INCLUDE: the fix-up of the wheels' exported Python include paths.
  if ! { cmake -S "$pkg" -B "$build/$name" \
          -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
          -DCMAKE_INSTALL_PREFIX="$prefix" \
          -DCMAKE_PROJECT_INCLUDE="$here/wheels_prefix_fixup.cmake" \
          -DPython3_EXECUTABLE="$py" -DPython3_FIND_VIRTUALENV=ONLY \
        && cmake --build "$build/$name" -j "$(nproc)" \
        && cmake --install "$build/$name"; } > "$build/$name.log" 2>&1; then
    tail -40 "$build/$name.log" >&2
    echo "building $pkg against the wheels failed" >&2
    exit 1
  fi
done

cat > "$prefix/env.sh" <<ENV
# Source me: rclpy of $venv with the interfaces generated into $prefix.
export PATH="$venv/bin:\$PATH"
export AMENT_PREFIX_PATH="$prefix:$venv\${AMENT_PREFIX_PATH:+:\$AMENT_PREFIX_PATH}"
export PYTHONPATH="$prefix/lib/python$pyver/site-packages\${PYTHONPATH:+:\$PYTHONPATH}"
export LD_LIBRARY_PATH="$prefix/lib:$venv/lib\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
ENV
echo "rclpy environment: source $prefix/env.sh"
