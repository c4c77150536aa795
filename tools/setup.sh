#!/usr/bin/env bash
# Installs the Debian 12 packages jetpick needs to build, test and plot.
# Skips apt entirely when everything is already installed, so it is cheap to run every time.
set -euo pipefail

packages=(
  g++ cmake pkg-config git clang-format
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libeigen3-dev libfftw3-dev
  catch2 libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  python3 python3-numpy python3-matplotlib python3-scipy python3-meshio parallel
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
