# Shared set-up of ./scripts/demo and ./scripts/test (sourced): installs the Debian packages
# that are missing, then configures and builds. Quick when nothing changed.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${TRACER_BUILD_DIR:-$ROOT/build}
PACKAGES=(cmake g++ make freecad-python3 libocct-modeling-algorithms-dev libocct-data-exchange-dev
          libeigen3-dev pybind11-dev python3-dev libboost-dev libtbb-dev libgtest-dev
          libbenchmark-dev xvfb xauth python3-numpy python3-scipy python3-pil dpkg-dev file)

tracer_install_packages() {
  local missing=() p
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "== installing Debian packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
  fi
}

tracer_build() {
  echo "== building in $BUILD"
  # FreeCAD runs /usr/bin/python3: the module must be built for it, not for the python3 on PATH.
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=/usr/bin/python3 "$@" >/dev/null
  cmake --build "$BUILD" -j"$(nproc)"
}
