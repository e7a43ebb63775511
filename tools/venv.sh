#!/usr/bin/env bash
# Creates .venv on Debian's python3 (so it sees python3-torch and python3-onnx) and installs
# onnxruntime from PyPI into it. Idempotent: a venv that already imports onnxruntime is kept.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
if ! "$venv/bin/python" -c "import onnxruntime" 2>/dev/null; then
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check onnxruntime
fi
"$venv/bin/python" -c "import onnxruntime, torch; print('venv:', '$venv', 'onnxruntime', onnxruntime.__version__, 'torch', torch.__version__)"
