#!/usr/bin/env bash
# Sets up a Debian 12 machine for clvr (installs only the packages that are
# missing), builds it, and then renders the demo or runs the tests:
#   tools/dev.sh demo    -> build/demo.png on the default OpenCL device
#   tools/dev.sh test    -> the whole ctest suite on PoCL's CPU device
#   tools/dev.sh build   -> set up and build only
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-demo}
build=${CLVR_BUILD_DIR:-build}

packages=(build-essential cmake pkg-config pocl-opencl-icd ocl-icd-opencl-dev opencl-headers
          opencl-clhpp-headers libglm-dev libopenimageio-dev libgtest-dev nlohmann-json3-dev
          libcli11-dev libxxhash-dev zlib1g-dev libpng-dev pybind11-dev python3-dev python3-numpy python3-pytest
          python3-matplotlib libopenmpi-dev openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "clvr: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$(nproc)"

case "$mode" in
  demo)
    "$build/src/clvr" render --demo -o "$build/demo.png" --stats "$build/demo-stats.json"
    echo "clvr: see $build/demo.png"
    ;;
  test)
    cd "$build" && ctest --output-on-failure -j"$(nproc)"
    ;;
  build) ;;
  *) echo "usage: tools/dev.sh demo|test|build" >&2; exit 2 ;;
esac
