#!/usr/bin/env bash
# The main job: set up, build, and run experiments/quickstart.yaml.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/bin/mapmaker run experiments/quickstart.yaml
