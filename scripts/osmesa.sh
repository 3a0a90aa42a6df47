#!/usr/bin/env bash
# Headless IsoKD without an X server: builds (once, cached outside the clone) GLEW and VTK 9.1
# from Debian 12's own sources for OSMesa with no X, then IsoKD's VTK modules against that VTK
# into build-osmesa/, runs the mapper's regression-image tests there with DISPLAY unset and no
# Xvfb, and renders the Data/ default to isokd-osmesa.png. Idempotent: a second run reuses the
# cached VTK and rebuilds only what changed.
#
# Cache: ${ISOKD_CACHE_DIR:-~/.cache/isokd}/vtk-<version>-osmesa-<options hash>/ (its prefix/
# holds the installed VTK; delete the folder to rebuild; ISOKD_OSMESA_VTK_ONLY=1 stops after that
# build). The entry counts as published only once its `complete` marker exists; until then its
# work/ folder holds the sources and the ninja build, so an interrupted build resumes where it
# stopped. A lock file beside the entry (flock) makes a second run at the same time wait for the
# first instead of deleting its build. Python wrapping is off in this VTK: wrapping triples the
# build, so the headless checks are the C++ tests. The dependency is built at -O1 (half the
# compile time of -O3; these tests spend their time in IsoKD's own code and in Mesa).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

VTK_SOURCE_PACKAGE=vtk9
VTK_VERSION=9.1.0
GLEW_VERSION=2.2.0
# What IsoKD's modules, tests and tool need; their dependencies come with them.
VTK_MODULES=(RenderingOpenGL2 RenderingVolumeOpenGL2 IOXML IOImage InteractionStyle TestingRendering
  FiltersSources FiltersCore ImagingCore)
# Debian's tarball has these vendored libraries removed: use the system's.
VTK_EXTERNAL=(doubleconversion eigen expat freetype gl2ps glew hdf5 jpeg jsoncpp libproj libxml2 lz4 lzma
  netcdf ogg png sqlite theora tiff utf8 zlib)
OSMESA_PACKAGES=(libosmesa6-dev dpkg-dev libjsoncpp-dev libogg-dev libsqlite3-dev libproj-dev libhdf5-dev)

vtk_options() {
  local options=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_C_FLAGS_RELEASE=-O1 -DNDEBUG"
    "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DBUILD_SHARED_LIBS=ON -DVTK_BUILD_TESTING=OFF
    -DVTK_WRAP_PYTHON=OFF -DVTK_ENABLE_REMOTE_MODULES=OFF -DVTK_ENABLE_WRAPPING=OFF
    -DVTK_OPENGL_HAS_OSMESA=ON -DVTK_USE_X=OFF -DVTK_DEFAULT_RENDER_WINDOW_OFFSCREEN=ON
    -DVTK_GROUP_ENABLE_Imaging=DONT_WANT -DVTK_GROUP_ENABLE_MPI=DONT_WANT -DVTK_GROUP_ENABLE_Qt=DONT_WANT
    -DVTK_GROUP_ENABLE_Rendering=DONT_WANT -DVTK_GROUP_ENABLE_StandAlone=DONT_WANT
    -DVTK_GROUP_ENABLE_Views=DONT_WANT -DVTK_GROUP_ENABLE_Web=DONT_WANT)
  local m
  for m in "${VTK_MODULES[@]}"; do options+=("-DVTK_MODULE_ENABLE_VTK_$m=YES"); done
  for m in "${VTK_EXTERNAL[@]}"; do options+=("-DVTK_MODULE_USE_EXTERNAL_VTK_$m=ON"); done
  printf '%s\n' "${options[@]}"
}

CACHE_ROOT="${ISOKD_CACHE_DIR:-$HOME/.cache/isokd}"
OPTIONS_HASH="$( (echo "$VTK_VERSION glew-$GLEW_VERSION"; vtk_options) | sha256sum | cut -c1-12)"
CACHE="$CACHE_ROOT/vtk-$VTK_VERSION-osmesa-$OPTIONS_HASH"
PREFIX="$CACHE/prefix"

# apt-get source needs a deb-src entry: added for that step only, then removed again.
fetch_debian_sources() {
  local into="$1"
  shift
  local list=/etc/apt/sources.list.d/isokd-deb-src.sources
  if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
    sed 's/^Types: .*/Types: deb-src/' /etc/apt/sources.list.d/debian.sources >"$list"
  else
    grep -h '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' >"${list%.sources}.list"
    list="${list%.sources}.list"
  fi
  apt-get update -qq
  (cd "$into" && apt-get source -qq "$@")
  rm -f "$list"
  apt-get update -qq
}

# Each step is skipped or resumed when an earlier, interrupted run got that far.
build_vtk() {
  echo "isokd osmesa: building GLEW $GLEW_VERSION and VTK $VTK_VERSION for OSMesa into $CACHE (once)"
  local work="$CACHE/work"
  if [[ ! -f "$work/sources-complete" ]]; then
    rm -rf "$work/sources"
    mkdir -p "$work/sources"
    fetch_debian_sources "$work/sources" glew "$VTK_SOURCE_PACKAGE"
    touch "$work/sources-complete"
  else
    echo "isokd osmesa: resuming the build in $work"
  fi
  # Debian's libglew is built for GLX only; VTK on OSMesa needs GLEW built for OSMesa.
  local glew
  glew="$(find "$work/sources" -maxdepth 1 -type d -name 'glew-*' | head -1)"
  # Into $PREFIX/lib, VTK's RUNPATH: Debian's GLX-only libGLEW.so.2.2 has the same soname, and the
  # loader would take it from the system folders otherwise ("GLEW could not be initialized").
  make -C "$glew" -j"$(nproc)" SYSTEM=linux-osmesa GLEW_DEST="$PREFIX" LIBDIR="$PREFIX/lib" glew.lib.shared >/dev/null
  make -C "$glew" SYSTEM=linux-osmesa GLEW_DEST="$PREFIX" LIBDIR="$PREFIX/lib" install.lib install.include >/dev/null
  local glewlib
  glewlib="$(find "$PREFIX" -name 'libGLEW.so' | head -1)"
  local vtk
  vtk="$(find "$work/sources" -maxdepth 1 -type d -name 'vtk9-*' | head -1)"
  if [[ ! -f "$work/build/build.ninja" ]]; then
    mapfile -t options < <(vtk_options)
    cmake -S "$vtk" -B "$work/build" -G Ninja "${options[@]}" -DCMAKE_INSTALL_PREFIX="$PREFIX" \
      -DCMAKE_INSTALL_RPATH="$PREFIX/lib" -DGLEW_INCLUDE_DIR="$PREFIX/include" -DGLEW_LIBRARY="$glewlib" >/dev/null
  fi
  local start=$SECONDS
  cmake --build "$work/build" --parallel "$(nproc)"
  cmake --install "$work/build" >/dev/null
  echo "isokd osmesa: VTK built in $((SECONDS - start)) s"
  # Published: from here on other runs use the prefix and never write into it.
  touch "$CACHE/complete"
  rm -rf "$work"
}

isokd_install_packages
isokd_install_packages_from OSMESA_PACKAGES
if [[ ! -f "$CACHE/complete" ]]; then
  mkdir -p "$CACHE"
  # One builder per cache entry; the lock is released when the build is published.
  exec {lock}>"$CACHE.lock"
  if ! flock -n "$lock"; then
    echo "isokd osmesa: another run is building $CACHE; waiting for it"
    flock "$lock"
  fi
  if [[ ! -f "$CACHE/complete" ]]; then
    build_vtk
  fi
  exec {lock}>&-
fi
VTK_DIR="$(dirname "$(find "$PREFIX" -name vtk-config.cmake | head -1)")"
if [[ "${ISOKD_OSMESA_VTK_ONLY:-0}" == 1 ]]; then
  exit 0
fi

# IsoKD's VTK modules and tests against that VTK (no ParaView: no plugin, no Python tests).
BUILD="$ISOKD_ROOT/build-osmesa"
if [[ ! -f "$BUILD/build.ninja" ]]; then
  cmake -S "$ISOKD_ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DISOKD_USE_PARAVIEW=OFF -DVTK_DIR="$VTK_DIR"
fi
cmake --build "$BUILD" --parallel "$(nproc)"
# No X server at all: VTK's render window must be OSMesa's.
env -u DISPLAY -u XAUTHORITY ctest --test-dir "$BUILD" --output-on-failure --timeout 900 "$@"
env -u DISPLAY -u XAUTHORITY "$BUILD/bin/isokd-vtk-render" "$ISOKD_ROOT/Data/marschner_lobb.vti" 0.5 \
  "$ISOKD_ROOT/isokd-osmesa.png"
echo "wrote $ISOKD_ROOT/isokd-osmesa.png"
