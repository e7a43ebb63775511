#!/usr/bin/env bash
# Installs the Debian packages sigcl needs to build, test and run its reference tools.
# Idempotent and non-interactive; run as root (or with sudo available) on Debian 12.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers pocl-opencl-icd clinfo
  libclblast-dev libeigen3-dev
  libonnx-dev libprotobuf-dev protobuf-compiler
  catch2 libcli11-dev nlohmann-json3-dev
  libsndfile1-dev libsoxr-dev libzip-dev zlib1g-dev
  python3-torch python3-onnx python3-numpy python3-venv python3-matplotlib
  espeak-ng
  libopenblas0-pthread
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "sigcl: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "sigcl: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

# libopenblas0-pthread is for the PyTorch peer of bench/compare, which loads it through
# LD_LIBRARY_PATH. Installing it makes Debian's alternatives switch libblas.so.3 and
# liblapack.so.3 to OpenBLAS for every program; keep the reference BLAS the default, which
# tools/test_reference.py needs to regenerate tests/data byte for byte.
for lib in blas lapack; do
  ref="/usr/lib/x86_64-linux-gnu/$lib/lib$lib.so.3"
  if [ -e "$ref" ]; then
    $sudo update-alternatives --quiet --set "lib$lib.so.3-x86_64-linux-gnu" "$ref"
  fi
done
