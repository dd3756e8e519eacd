#!/usr/bin/env bash
# Builds plane_ground (if needed) and runs the whole test suite: ctest, then the Python package's
# pytest suite (scripts/test_python.sh). Tests that need the real scans of ../shared/data (or
# PLANE_GROUND_DATA_DIR) skip, saying so, when the folder is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j 2
scripts/test_python.sh
