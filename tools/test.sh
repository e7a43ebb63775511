#!/usr/bin/env bash
# README command 2: installs what is missing, builds, and runs the whole test suite on the
# OpenCL device (SIGCL_DEVICE, else the default rule). Tests that need a device fail without one.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/build.sh"
"$root/tools/venv.sh"  # ONNX Runtime, for the test that checks sigcl against it
ctest --test-dir "$root/build" --output-on-failure -j"$(nproc)"
