#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install the packages, build (Release), and run the
# paper's two-particle scene (Fig. 2 sweep and Table 1 laws) into output/two_particle/, replacing
# what an earlier run left there (--force), so it can be run again.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
build/release/app/fracviz scenes/two_particle.json --force "$@"
