#!/usr/bin/env bash
# Runs a Python script in the PyVista venv (ISOKD_PYVISTA_PYTHON); exit 77 (ctest: skipped) with
# a message when there is none, unless CI is set, where a missing venv is a failure.
set -euo pipefail
if ! "${ISOKD_PYVISTA_PYTHON}" -c "import pyvista" 2>/dev/null; then
  echo "no PyVista venv at ${ISOKD_PYVISTA_PYTHON} (scripts/test.sh makes it): skipped"
  if [[ -n "${CI:-}" ]]; then
    exit 1
  fi
  exit 77
fi
exec "${ISOKD_PYVISTA_PYTHON}" "$@"
