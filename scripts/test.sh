#!/usr/bin/env bash
# Builds and runs the whole test suite twice: an optimised build, then an ASan+UBSan build.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
ctest --test-dir build --output-on-failure -j2
if [ "${ROCKCAL_SKIP_SANITIZE:-0}" != 1 ]; then
  scripts/setup.sh build-sanitize -DROCKCAL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
  ctest --test-dir build-sanitize --output-on-failure -j2
fi
