#!/usr/bin/env bash
# Installs the Debian packages heavekit builds with, only those missing. With the argument
# `notebooks`: those the notebooks run with (Debian's Jupyter, NumPy, SciPy, Matplotlib);
# with `fuzz`: clang and its libFuzzer runtime; with `embedded`: the Cortex-M cross toolchain
# and QEMU.
# Non-interactive; uses sudo only when not root. Safe to run repeatedly.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libnlopt-dev libnlopt-cxx-dev coinor-libipopt-dev
  libboost-dev libcli11-dev nlohmann-json3-dev catch2 libbenchmark-dev
)
case "${1:-}" in
  notebooks) packages=(jupyter-nbconvert python3-ipykernel python3-matplotlib python3-numpy python3-scipy) ;;
  fuzz) packages+=(clang libclang-rt-14-dev) ;;
  embedded) packages=(gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi qemu-system-arm) ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
