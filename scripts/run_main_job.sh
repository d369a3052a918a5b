#!/usr/bin/env bash
# Set up (install missing Debian packages, build), generate the simulated rawlogs the shipped
# configs read, and run the main job on its default config.
# Usage: scripts/run_main_job.sh [CONFIG] [extra `strata run` options]
set -euo pipefail
source "$(dirname "$0")/common.sh"
strata_install_dependencies
strata_build -DSTRATA_BUILD_TESTS=OFF -DSTRATA_BUILD_BENCH=OFF
config="${1:-$STRATA_ROOT/configs/urban_3dlaser.ini}"
shift || true
# Simulated data is generated from the world files, never committed (kept while up to date).
sh "$STRATA_ROOT/datasets/worlds/generate_rawlogs.sh" "$STRATA_BUILD_DIR" \
  "$STRATA_ROOT/datasets/worlds/generated" campus_acquisition
out="$STRATA_ROOT/runs/$(basename "$config" .ini)"
"$STRATA_BUILD_DIR/bin/strata" run "$config" -o "$out" --overwrite "$@"
echo "strata: run folder $out (run.json, trajectory.tum and one folder per instance)"
