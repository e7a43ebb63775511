#!/usr/bin/env bash
# Checks that C++ sources follow .clang-format (clang-format-14 --dry-run --Werror); prints each
# file and line that would change and exits 1 if any would. Usage:
#   tools/check-format.sh              every tracked *.h / *.cpp of the repository
#   tools/check-format.sh FILE...      only these files
# kernels/*.cl are not checked: clang-format mangles their macro bodies (statement macros without
# semicolons, _Pragma("unroll") loops), so OpenCL C is kept readable by hand.
# Fix a file with: clang-format-14 -i FILE
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
clang_format="${CLANG_FORMAT:-clang-format-14}"
command -v "$clang_format" >/dev/null ||
  { echo "tools/check-format.sh: $clang_format not found (tools/install-deps.sh installs it)" >&2; exit 2; }

files=("$@")
if [ ${#files[@]} -eq 0 ]; then
  mapfile -t files < <(git -C "$root" ls-files '*.h' '*.cpp' | sed "s|^|$root/|")
fi
[ ${#files[@]} -gt 0 ] || { echo "tools/check-format.sh: no files to check" >&2; exit 2; }

bad=0
for f in "${files[@]}"; do
  [ -f "$f" ] || { echo "tools/check-format.sh: $f: no such file" >&2; exit 2; }
  # --style=file looks for .clang-format from the file's folder up; name ours for files outside.
  if ! "$clang_format" --dry-run --Werror --style="file:$root/.clang-format" "$f" 2>/dev/null; then
    "$clang_format" --dry-run --style="file:$root/.clang-format" "$f" 2>&1 | grep -m 3 'warning' >&2 || true
    bad=$((bad + 1))
  fi
done
if [ "$bad" -ne 0 ]; then
  echo "tools/check-format.sh: $bad of ${#files[@]} file(s) not formatted (clang-format-14 -i FILE)" >&2
  exit 1
fi
echo "tools/check-format.sh: ${#files[@]} file(s) formatted"
