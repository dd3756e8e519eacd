#!/usr/bin/env bash
# Builds the Python package into a virtual environment of its own (build/python-venv, from PyPI:
# scikit-build-core, nanobind, NumPy, PyYAML, pytest) with `pip install .` and runs its pytest suite
# (python/tests). The package binds plane_ground::core only: its build looks for no PCL, and a test
# checks that the module links none. Real-scan tests skip, saying so, without ../shared/data.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=build/python-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install -q --upgrade pip
"$venv/bin/python" -m pip install -q "scikit-build-core>=0.10" "nanobind>=2.0" "numpy>=1.21" \
  "pyyaml>=5.4" "pytest>=7" "rosbags>=0.10" "dask[distributed]"
# Without build isolation: the build uses the environment's scikit-build-core and nanobind above.
"$venv/bin/python" -m pip install -q --no-build-isolation .
# `pip wheel .` too: the wheel holds the module and its type stubs.
rm -rf build/python-wheel
"$venv/bin/python" -m pip wheel -q --no-build-isolation --no-deps . -w build/python-wheel
"$venv/bin/python" - <<'PY'
import glob, sys, zipfile
names = zipfile.ZipFile(glob.glob("build/python-wheel/plane_ground-*.whl")[0]).namelist()
for wanted in ("plane_ground/_plane_ground.pyi", "plane_ground/py.typed", "plane_ground/bag.py"):
    if wanted not in names:
        sys.exit(f"the wheel lacks {wanted}")
if not any(n.startswith("plane_ground/_plane_ground.") and n.endswith(".so") for n in names):
    sys.exit("the wheel lacks the compiled module")
PY
PLANE_GROUND_BUILD_DIR="$PWD/build" "$venv/bin/python" -m pytest -q python/tests
