#!/usr/bin/env bash
# Install the Debian packages this project needs, only those missing (idempotent).
set -euo pipefail
packages=(yade python3-numpy python3-scipy python3-pandas python3-matplotlib python3-pytest
          python3-pytest-xdist pybind11-dev python3-dev cmake g++ make git)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
