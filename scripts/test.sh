#!/usr/bin/env bash
# Quick start 2: install what is missing, check the format, build, and run the whole test suite under xvfb-run,
# then Core built by clang (scripts/clang.sh), the sanitizer build and the fuzzers (scripts/sanitize.sh;
# ISOKD_SKIP_SANITIZE=1 skips them).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
isokd_install_packages
# One format for the whole tree (.clang-format): a change that is not formatted fails here.
if git -C "$ISOKD_ROOT" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  git -C "$ISOKD_ROOT" ls-files -z -- '*.h' '*.cxx' | (cd "$ISOKD_ROOT" && xargs -0 clang-format-14 --dry-run -Werror)
fi
# README's performance table is the one bench/readme_table.py makes from bench/results/.
python3 "$ISOKD_ROOT/bench/readme_table.py" --check
isokd_pyvista_venv
isokd_build
cd "$ISOKD_ROOT/build"
# -noreset: without it Xvfb resets (and re-reads its auth file) whenever its last client leaves, and a
# client connecting in that moment is refused ("bad X server connection"): a flaky MPI test in CI.
xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --output-on-failure --timeout 900 "$@"
# The same kernels and frames from clang (Core and its tests, build-clang/).
"$ISOKD_ROOT/scripts/clang.sh"
if [[ "${ISOKD_SKIP_SANITIZE:-0}" != 1 ]]; then
  "$ISOKD_ROOT/scripts/sanitize.sh"
fi
