#!/usr/bin/env bash
# GCC and clang build the same kernels and draw the same frames (run by scripts/test.sh): a
# clang 14 release build of Core and its tests (build-clang/, without VTK) runs Core's unit
# tests, and its frame digests (isokd-frame-digest: each kernel this CPU runs on the scenes of
# Core/Testing/KernelScenes.h) must equal those of the GCC build in build/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
CLANG_PACKAGES=(clang-14 libomp-14-dev)
isokd_install_packages_from CLANG_PACKAGES

build="$ISOKD_ROOT/build-clang"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$ISOKD_ROOT" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang-14 \
    -DCMAKE_CXX_COMPILER=clang++-14 -DISOKD_ENABLE_VTK=OFF
fi
cmake --build "$build" --parallel "$(nproc)" --target IsoKDCoreTests isokd-frame-digest
ctest --test-dir "$build" --output-on-failure --timeout 900 -L Core
gcc_frames=$("$ISOKD_ROOT/build/bin/isokd-frame-digest")
clang_frames=$("$build/bin/isokd-frame-digest")
if [[ "$gcc_frames" != "$clang_frames" ]]; then
  diff <(echo "$gcc_frames") <(echo "$clang_frames") || true
  echo "isokd clang: GCC's and clang's frames differ"
  exit 1
fi
echo "isokd clang: GCC and clang draw the same frames ($(wc -l <<<"$gcc_frames") scenes and kernels)"
