#!/usr/bin/env bash
# Builds the Python package on a machine that has no PCL, and tests it there: `.ci/run` runs this
# before scripts/install_deps.sh installs PCL, so CI shows that `pip install .` needs only a C++17
# compiler, CMake, Eigen 3 and Python (issue: the package binds plane_ground::core alone). As root
# it installs just those from Debian; it says whether PCL is present, and the suite fails if the
# module links any PCL library. The virtual environment (build/python-nopcl-venv) is separate from the
# one scripts/test_python.sh builds later, with the C++ tools beside it.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq g++ cmake ninja-build libeigen3-dev python3 python3-venv python3-dev \
    >/dev/null
fi
pcl_found=""
for place in /usr/include/pcl-*/pcl/pcl_base.h /usr/local/include/pcl-*/pcl/pcl_base.h \
  /usr/lib/*/libpcl_common.so* /usr/local/lib/libpcl_common.so*; do
  [ -s "$place" ] && pcl_found="$pcl_found $place"  # a real file, not an empty stand-in
done
if [ -n "$pcl_found" ]; then
  echo "plane_ground python: PCL is installed here ($pcl_found ); building anyway, the module's" \
    "links are checked below"
else
  echo "plane_ground python: no PCL on this machine (no pcl headers, no libpcl_common)"
fi
venv=build/python-nopcl-venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
"$venv/bin/python" -m pip install -q "scikit-build-core>=0.10" "nanobind>=2.0" "numpy>=1.21" \
  "pyyaml>=5.4" "pytest>=7"
"$venv/bin/python" -m pip install -q --no-build-isolation .
# The pytest suite, test_the_module_links_no_pcl among it (ldd); the tests that compare with the C++
# tools skip, saying so (no C++ build is pointed at), as do the bag and Dask tests (rosbags and
# dask are not installed here).
PLANE_GROUND_BUILD_DIR="$PWD/build/no-cpp-tools" "$venv/bin/python" -m pytest -q -rs python/tests
echo "plane_ground python: built, installed and tested without the C++ library's other layers"
