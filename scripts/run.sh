#!/usr/bin/env bash
# Installs what is missing, builds (reusing build/), and runs the main job.
# Until the dashboard lands this is a headless demo episode that prints live telemetry.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/scripts/setup.sh"
exec "$BUILD_DIR/bin/set-inspector" demo "$@"
