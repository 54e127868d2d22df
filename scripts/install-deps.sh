#!/usr/bin/env bash
# Installs the Debian 12 packages wakesweep needs, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake pkg-config libeigen3-dev libhdf5-dev hdf5-tools libyaml-cpp-dev
      libcli11-dev libfmt-dev catch2 libbenchmark-dev libopenmpi-dev openmpi-bin clang-format
      python3-h5py python3-numpy python3-matplotlib python3-pandas python3-pytest python3-xarray
      python3-netcdf4 python3-h5netcdf python3-pil parallel git)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
