#!/usr/bin/env bash
# Installs the packages, builds, and runs every test through ctest.
# Usage: scripts/test.sh [release|debug|sanitize]   (default release)
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
scripts/install-deps.sh
scripts/build.sh "$preset"
ctest --preset "$preset" -j "$(nproc)"
