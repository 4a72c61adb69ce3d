#!/usr/bin/env bash
# Installs every Debian package dcflow needs (build, run, test, plot). Idempotent: quick when all is there.
set -euo pipefail
pkgs=(build-essential cmake pkg-config git clang-format
      petsc-dev libopenmpi-dev openmpi-bin libhdf5-openmpi-dev libeigen3-dev
      nlohmann-json3-dev
      python3 python3-numpy python3-matplotlib python3-h5py
      paraview python3-paraview) # pvbatch: the output tests open the snapshots in ParaView
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
