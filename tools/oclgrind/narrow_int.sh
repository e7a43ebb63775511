#!/usr/bin/env bash
# The evidence for docs/oclgrind.md "The noise NaN": builds narrow_int.c and runs
# narrow_int.cl on the default OpenCL device (PoCL), under the `oclgrind` launcher, and under
# it with -cl-opt-disable. Exit 0 when the reproduction still shows Oclgrind's bug (PoCL and
# unoptimised Oclgrind right, optimised Oclgrind wrong); 1 otherwise, so a fixed Oclgrind is
# noticed. `oclgrind --dump-spir` shows the IR it ran (docs/oclgrind.md quotes it).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cc -O1 -Wall -o "$tmp/narrow_int" "$here/narrow_int.c" -lOpenCL
set +e
"$tmp/narrow_int" "$here/narrow_int.cl"; pocl=$?
oclgrind "$tmp/narrow_int" "$here/narrow_int.cl"; opt=$?
oclgrind "$tmp/narrow_int" "$here/narrow_int.cl" -cl-opt-disable; noopt=$?
set -e
echo "exit codes (0 right, 3 wrong): PoCL $pocl, Oclgrind $opt, Oclgrind -cl-opt-disable $noopt"
[ "$pocl" -eq 0 ] && [ "$opt" -eq 3 ] && [ "$noopt" -eq 0 ]
