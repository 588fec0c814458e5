#!/usr/bin/env bash
# Exports numpy_export.yaml and reads it back with numpy (read_export.py).
# Skipped (exit 77) when no python3 with numpy and PyYAML is found: the PATH's
# python3 first, then the system's (a pyenv shim may lack Debian's python3-numpy).
# usage: numpy_export.sh MAPMAKER
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
py=
for c in python3 /usr/bin/python3; do
  if command -v "$c" >/dev/null && "$c" -c 'import numpy, yaml' 2>/dev/null; then py=$c; break; fi
done
[ -n "$py" ] || { echo "skipped: no python3 with numpy and yaml"; exit 77; }
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$1" --log-level warn export "$here/numpy_export.yaml" --out "$d" >/dev/null
"$py" "$here/read_export.py" "$d"
