#!/usr/bin/env bash
# Installs powderbench's build and test dependencies from Debian 12's packages.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config
  libcgal-dev libassimp-dev libeigen3-dev libnlopt-cxx-dev libosmesa6-dev libvtk9-dev
  libgtest-dev libgmock-dev libtbb-dev libpng-dev libstb-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libfmt-dev
  libplplot-dev plplot-driver-cairo libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev libomp-dev)  # the last three: libFuzzer for scripts/fuzz.sh
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
