#!/usr/bin/env bash
# Writes a manifest of N utterances (default 32) made of the demo speech (demo/), each named
# u<i>, for timing `sigcl generate` over devices and MPI ranks (docs/scaling.md).
# Usage: tools/scale_manifest.sh [N] [OUT.jsonl]
set -euo pipefail
n=${1:-32}
out=${2:-out/scale/manifest.jsonl}
demo=$(cd "$(dirname "$0")/../demo" && pwd)
mkdir -p "$(dirname "$out")"
: > "$out.tmp"
for ((i = 0; i < n; i++)); do
  printf '{"audio": "%s/speech.wav", "words": "%s/speech.TextGrid", "name": "u%d"}\n' \
    "$demo" "$demo" "$i" >> "$out.tmp"
done
mv "$out.tmp" "$out"
echo "$out: $n utterances"
