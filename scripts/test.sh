#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Only the tests need these: munge and Slurm's daemons and clients (tests/lab/slurm_e2e.sh starts
# its own cluster from them). On a machine with systemd, Debian enables their services on install.
TEST_PACKAGES=(munge slurmctld slurmd slurm-client)
source "$ROOT/scripts/setup.sh"
cd "$BUILD_DIR"
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
# The whole run (no ctest flags given, as in CI) also runs the unit and integration labels under
# AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh, build-sanitize/).
if [ $# -eq 0 ]; then bash "$ROOT/scripts/sanitize.sh"; fi
