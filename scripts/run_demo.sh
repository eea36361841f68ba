#!/usr/bin/env bash
# Set up everything if needed (scripts/bootstrap.sh), then run the main job:
# the paper's scenario (section 4) end to end through the three-node graph in
# lockstep, with its MCAP bag, the paper's figures and the metrics.
#
#   scripts/run_demo.sh [run_scenario.py options, e.g. --out DIR --duration S]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
scripts/bootstrap.sh
# The colcon setup scripts read unset variables: source them without `set -u`.
set +u
# shellcheck source=/dev/null
source scripts/env.sh
set -u
exec python scripts/run_scenario.py config/scenarios/paper_ellipse.yaml "$@"
