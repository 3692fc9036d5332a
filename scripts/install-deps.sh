#!/usr/bin/env bash
# Installs the Debian 12 packages Lucent builds and tests with (as root, non-interactive).
# Does nothing when they are all present.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libnanoflann-dev libcli11-dev libfmt-dev libpng-dev libjpeg62-turbo-dev libtbb-dev libomp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # GL renderer and viewer (built by default when present; CI tests them on llvmpipe)
  libepoxy-dev libegl-dev libegl1-mesa-dev libegl-mesa0 libglx-mesa0 libgl1-mesa-dri libglfw3-dev libimgui-dev
  nlohmann-json3-dev xvfb xauth
  # lucent animate: H.264 video through the ffmpeg program (and ffprobe in the tests)
  ffmpeg
  # scale bars and north arrows on report figures (the font Cairo draws them with)
  libcairo2-dev fonts-dejavu-core
  liblzf-dev libpugixml-dev libboost-dev
  # mpirun -np P lucent render|normals (LUCENT_MPI, built when present; CI tests P = 2, 3)
  openmpi-bin libopenmpi-dev
  # Python module and its tests (for /usr/bin/python3), man pages, the .deb's dependencies
  pybind11-dev python3-dev python3-numpy python3-pytest help2man dpkg-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The independent LAZ decoder of the cross-checks, npm laz-perf (tests/lazperf), runs under
# node: Debian's nodejs and npm unless a node with its own npm is already installed (a
# NodeSource nodejs bundles npm and conflicts with Debian's npm package).
command -v node > /dev/null || missing+=(nodejs)
command -v npm > /dev/null || missing+=(npm)
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
