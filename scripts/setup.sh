#!/usr/bin/env bash
# Installs what is missing (Debian packages, then the npm packages package-lock.json pins), then
# configures and builds into build/.
# Sourced by scripts/run.sh and scripts/test.sh; safe to run again: it does nothing when all is there.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"

# Build toolchain and libraries (docs/architecture.md, "Dependencies", says why each one is here).
PACKAGES=(
  g++ cmake make pkg-config ca-certificates
  libmujoco-dev libmujoco-samples libeigen3-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  libosmesa6-dev libcpp-httplib-dev libturbojpeg0-dev ffmpeg libcairo2-dev
  python3-torch libopenblas0-pthread libtorch-dev pybind11-dev python3-dev python3-pytest
  chromium
)
# scripts/test.sh adds the test-only packages (TEST_PACKAGES: the Slurm cluster its e2e test starts).
PACKAGES+=(${TEST_PACKAGES[@]+"${TEST_PACKAGES[@]}"})

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null 2>&1; then sudo "$@"
  else echo "setup: need root (or sudo) to install: ${MISSING[*]}" >&2; exit 1
  fi
}

MISSING=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || MISSING+=("$p")
done
# Node and npm (the dashboard's uPlot, the browser test's playwright-core): Debian's only where no npm
# is on PATH at all; a Node/npm installed some other way conflicts with Debian's npm package.
command -v npm >/dev/null 2>&1 || MISSING+=(nodejs npm)
if [ ${#MISSING[@]} -gt 0 ]; then
  echo "setup: installing ${MISSING[*]}"
  as_root apt-get update
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${MISSING[@]}"
fi

# The npm packages, exactly as package-lock.json pins them (.npmrc keeps registry hosts out of the
# lockfile): again only when node_modules is missing or older than the lockfile.
if [ ! -f "$ROOT/node_modules/.package-lock.json" ] ||
   [ "$ROOT/package-lock.json" -nt "$ROOT/node_modules/.package-lock.json" ]; then
  echo "setup: npm ci (node_modules missing or older than package-lock.json)"
  (cd "$ROOT" && npm ci --no-audit --no-fund)
fi

JOBS="$(nproc 2>/dev/null || echo 2)"
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j"$JOBS"
