#!/usr/bin/env bash
# Installs what is missing, builds the release build, and runs every test there (ctest; flags go to
# ctest). The sanitizer run is scripts/sanitize.sh; CI (.ci/run) runs both.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Only the tests need these: munge and Slurm's daemons and clients (tests/lab/slurm_e2e.sh starts
# its own cluster from them). On a machine with systemd, Debian enables their services on install.
TEST_PACKAGES=(munge slurmctld slurmd slurm-client)
source "$ROOT/scripts/setup.sh"
cd "$BUILD_DIR"
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
