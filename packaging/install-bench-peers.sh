#!/usr/bin/env bash
# Installs the optional peers `rvx bench peers` compares our caster with: VTK 9's CPU ray caster
# through Debian's Python bindings (python3-vtk9; not libvtk9-dev, which would pull a JDK, MPI,
# GDAL and ffmpeg into the build), and Xvfb, since VTK's render window needs an X display even
# off screen. Nothing in the build or the tests needs these; without them the bench skips VTK
# with a note. Idempotent: changes nothing when all are present.
set -euo pipefail

packages=(python3-vtk9 xvfb xauth libgl1-mesa-dri)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-bench-peers: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
echo "install-bench-peers: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
