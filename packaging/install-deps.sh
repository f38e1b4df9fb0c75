#!/usr/bin/env bash
# Installs every Debian 12 package RenderVox needs to build, test and run its demo.
# Idempotent: when everything is already installed it changes nothing and needs no network.
set -euo pipefail

packages=(
  # toolchain
  cmake ninja-build g++ ccache pkg-config
  # the sanitizer stage of .ci/run and the fuzz harnesses (clang's ASan, UBSan, libFuzzer)
  clang libclang-rt-dev
  # libraries
  libinsighttoolkit5-dev libdcmtk-dev libopenmesh-dev libglm-dev qt6-base-dev libtbb-dev
  libpng-dev zlib1g-dev nlohmann-json3-dev
  # tests and benchmarks (xvfb + xauth: the main-window screenshot test; dicom3tools: dciodvfy
  # validates the Secondary Captures; fonts-dejavu-core: the fonts the window baseline was made with)
  libgtest-dev libbenchmark-dev xvfb xauth dicom3tools fonts-dejavu-core
  # real data the tests and benchmarks read
  mricron-data python3-pydicom libcgal-demo
  # optional peer for the surface benchmark
  libembree-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
