#!/usr/bin/env bash
# The fixture of the render checks: the demo generated on the tiny model (fast), with BVH, glTF
# and summary, then rendered with the speech and highlights: MP4, PNG sheet, HTML, glTF from npz.
# Usage: make_outputs.sh SIGCL SOURCE_DIR OUT_DIR
set -euo pipefail
sigcl="$1" src="$2" out="$3"
rm -rf "$out"
mkdir -p "$out"
"$sigcl" generate --model "$src/tests/data/tiny.onnx" --steps 4 -q \
  --audio "$src/demo/speech.wav" --words "$src/demo/speech.TextGrid" \
  --tags "$src/demo/tags.json" --bank "$src/demo/bank" \
  --out "$out/demo.npz" --bvh "$out/demo.bvh" --gltf "$out/demo.glb"
"$sigcl" render "$out/demo.npz" --audio "$src/demo/speech.wav" --summary "$out/demo.json" \
  --out "$out/demo.mp4" --png "$out/demo.png" --html "$out/demo.html" --gltf "$out/from_npz.glb"
