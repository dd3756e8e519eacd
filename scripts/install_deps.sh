#!/usr/bin/env bash
# Installs what plane_ground needs to build, test and benchmark on Debian 12 (bookworm).
# Run as root (or through sudo). Nothing is downloaded at configure time: this is the only install step.
set -euo pipefail
if [ "$(id -u)" -ne 0 ]; then
  exec sudo "$0" "$@"
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq \
  build-essential cmake ninja-build pkg-config \
  libpcl-dev libeigen3-dev \
  libgtest-dev libgmock-dev libbenchmark-dev \
  libyaml-cpp-dev libpng-dev \
  clang libclang-rt-14-dev libomp-14-dev \
  python3 python3-venv python3-dev >/dev/null
echo "plane_ground: dependencies installed"
