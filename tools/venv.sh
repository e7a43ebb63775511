#!/usr/bin/env bash
# Creates .venv on Debian's python3 (so it sees python3-torch and python3-onnx) and installs
# onnxruntime and librosa (pinned: tools/sigcl-eval's beat consistency needs the onset detector
# the field's numbers were made with) from PyPI into it. Idempotent: a venv that already imports
# them is kept.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
if ! "$venv/bin/python" -c "import onnxruntime" 2>/dev/null; then
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check onnxruntime
fi
if ! "$venv/bin/python" -c "import librosa" 2>/dev/null; then
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check librosa==0.10.2.post1
fi
"$venv/bin/python" -c "import onnxruntime, torch; print('venv:', '$venv', 'onnxruntime', onnxruntime.__version__, 'torch', torch.__version__)"
