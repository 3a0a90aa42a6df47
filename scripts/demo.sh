#!/usr/bin/env bash
# Quick start 1: install what is missing, build, and render the embedded default volume
# (Data/marschner_lobb.vti) to isokd-demo.png in the repository root.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
isokd_install_packages
isokd_build
"$ISOKD_ROOT/build/bin/isokd" render "$ISOKD_ROOT/Data/marschner_lobb.vti" \
  --iso 0.5 --size 800x800 -o "$ISOKD_ROOT/isokd-demo.png" "$@"
echo "wrote $ISOKD_ROOT/isokd-demo.png"
