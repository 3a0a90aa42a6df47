#!/usr/bin/env bash
# Standing checks for undefined behaviour and memory errors (run by scripts/test.sh):
#  1. an AddressSanitizer + UndefinedBehaviorSanitizer build (gcc, -fno-sanitize-recover=all)
#     of Core, the isokd tool and the VtkCore and Filters modules in build-sanitize/, running their tests:
#     Core's unit tests, the CLI tests and the real-volume tests (renders, verify) on ../shared;
#  2. the libFuzzer targets of Fuzz/ (clang, the same sanitizers; the attached-tree target links
#     the VtkCore module built by clang against ParaView's VTK) in build-fuzz/, each for
#     ISOKD_FUZZ_SECONDS (default 60) from the seed corpus in Fuzz/corpus/. A crash leaves its
#     input in build-fuzz/ (crash-*) and fails the script.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
SANITIZE_PACKAGES=(clang-14 libclang-rt-14-dev libomp-14-dev)
isokd_install_packages
isokd_install_packages_from SANITIZE_PACKAGES
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1"

build="$ISOKD_ROOT/build-sanitize"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$ISOKD_ROOT" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISOKD_SANITIZE=ON
fi
cmake --build "$build" --parallel "$(nproc)" --target IsoKDCoreTests IsoKDAppsTests IsoKDFiltersTests isokd
# The Python tests load the libraries into pvpython, which is not built with the sanitizers.
ctest --test-dir "$build" --output-on-failure --timeout 900 -L "Core|Apps|Filters" -E "^python\."

fuzz="$ISOKD_ROOT/build-fuzz"
if [[ ! -f "$fuzz/build.ninja" ]]; then
  cmake -S "$ISOKD_ROOT" -B "$fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
    -DCMAKE_CXX_COMPILER=clang++-14 -DISOKD_SANITIZE=ON -DISOKD_FUZZ=ON
fi
cmake --build "$fuzz" --parallel "$(nproc)" --target FuzzCellIntersection FuzzKdTreeStorage FuzzCameraRays \
  FuzzAttachedTree FuzzRawVolume
for target in cell_intersection:CellIntersection kdtree_storage:KdTreeStorage camera_rays:CameraRays \
  attached_tree:AttachedTree raw_volume:RawVolume; do
  corpus="${target%%:*}"
  mkdir -p "$fuzz/corpus/$corpus"
  echo "isokd sanitize: fuzzing ${target##*:} for ${ISOKD_FUZZ_SECONDS:-60} s"
  (cd "$fuzz" && "$fuzz/bin/Fuzz${target##*:}" -max_total_time="${ISOKD_FUZZ_SECONDS:-60}" -timeout=10 \
    -print_final_stats=1 "$fuzz/corpus/$corpus" "$ISOKD_ROOT/Fuzz/corpus/$corpus" 2>&1 | tail -12)
done
echo "isokd sanitize: clean"
