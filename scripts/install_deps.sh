#!/usr/bin/env bash
# Installs softdob's build and run dependencies from Debian's packages.
# Idempotent: when every package is already installed it does nothing (no apt-get call).
set -euo pipefail
PACKAGES=(
  g++ cmake make
  libeigen3-dev libceres-dev libnlopt-cxx-dev libgflags-dev libgoogle-glog-dev
  libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev nlohmann-json3-dev gnuplot-nox
  libsundials-dev
  libmujoco-dev libqhull-dev
  python3
  # The Python module (python/, issue 23): pybind11 and the interpreter's headers to build it,
  # NumPy to run it, pytest for its tests.
  pybind11-dev python3-dev python3-numpy python3-pytest
  chromium   # headless render check of softdob_estimate's report.html (scripts/check_report.sh)
)
missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
