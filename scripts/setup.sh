#!/usr/bin/env bash
# Shared set-up for demo.sh and test.sh: installs the Debian 12 packages IsoKD needs (only
# when one is missing), then configures and builds into build/. Idempotent: a second run
# installs nothing and only rebuilds what changed.
set -euo pipefail
ISOKD_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ISOKD_ROOT

ISOKD_PACKAGES=(
  cmake ninja-build g++ clang-format-14 pkg-config libglm-dev libgtest-dev libcli11-dev nlohmann-json3-dev
  xvfb xauth libgl1-mesa-dri x11-apps
  paraview paraview-dev python3-paraview python3-numpy python3-matplotlib python3-venv
  qtbase5-dev qttools5-dev libqt5svg5-dev libqt5opengl5-dev libboost-dev libgdal-dev
  libhdf5-mpi-dev libnetcdf-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  libtheora-dev libtiff-dev libjpeg-dev libpng-dev zlib1g-dev liblz4-dev liblzma-dev
  libxml2-dev libglew-dev libgl2ps-dev libfreetype-dev libexpat1-dev
  libdouble-conversion-dev libutfcpp-dev libeigen3-dev mpi-default-dev python3-dev
  python3-mpi4py mpi-default-bin libx11-dev libxt-dev libgl-dev qtxmlpatterns5-dev-tools libembree-dev
  python3-pil
)

# PyVista as its users on ParaView's VTK install it (README, "PyVista"): a venv over Debian's
# python3 and its site packages (ParaView's vtkmodules, numpy, matplotlib, Pillow), PyVista without
# its dependencies (the PyPI vtk wheel would shadow ParaView's VTK, whose libraries IsoKD links).
ISOKD_PYVISTA_VERSION=0.44.2
ISOKD_SCOOBY_VERSION=0.12.1

# Installs the Debian packages named in the array whose name is given (default ISOKD_PACKAGES)
# that are missing; nothing when all are there.
isokd_install_packages_from() {
  local -n wanted="$1"
  local missing=()
  for pkg in "${wanted[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  if ((${#missing[@]})); then
    echo "isokd setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
    local sudo=""
    if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
      "${missing[@]}"
  fi
}

isokd_install_packages() {
  isokd_install_packages_from ISOKD_PACKAGES
}

# build/pyvista-venv with the pinned PyVista (the Python tests of isokd.pyvista run in it);
# nothing to do when it is there with that version.
isokd_pyvista_venv() {
  local venv="$ISOKD_ROOT/build/pyvista-venv"
  if [[ -x "$venv/bin/python" ]] &&
    "$venv/bin/python" -c "import pyvista, sys; sys.exit(pyvista.__version__ != '$ISOKD_PYVISTA_VERSION')" 2>/dev/null; then
    return
  fi
  echo "isokd setup: PyVista $ISOKD_PYVISTA_VERSION into $venv"
  mkdir -p "$ISOKD_ROOT/build"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
  "$venv/bin/pip" install -q --no-deps "pyvista==$ISOKD_PYVISTA_VERSION" "scooby==$ISOKD_SCOOBY_VERSION"
}

isokd_build() {
  local build="$ISOKD_ROOT/build"
  if [[ ! -f "$build/build.ninja" ]]; then
    cmake -S "$ISOKD_ROOT" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build "$build" --parallel "$(nproc)"
}
