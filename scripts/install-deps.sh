#!/usr/bin/env bash
# Installs the Debian 12 packages the toolkit needs; skips those present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libsundials-dev libceres-dev libgoogle-glog-dev libeigen3-dev libboost-dev libode-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
  python3 python3-dev python3-numpy python3-scipy python3-matplotlib
  pybind11-dev python3-pybind11 python3-pytest python3-nbclient python3-ipykernel
  clang libclang-rt-dev
  valgrind
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO=sudo; else
    echo "install-deps: run as root to install ${missing[*]}" >&2; exit 2
  fi
else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
