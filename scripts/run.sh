#!/usr/bin/env bash
# Installs what is missing, builds (reusing build/), and starts the web inspector on
# http://127.0.0.1:8080/ with the shipped weights. Flags go to `set-inspector serve`.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/scripts/setup.sh"
exec "$BUILD_DIR/bin/set-inspector" serve "$@"
