#!/usr/bin/env bash
# README command 1: installs what is missing, builds, and runs sigcl's main job on its built-in
# default.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/build.sh"
"$root/build/sigcl" devices
"$root/build/sigcl" selftest
