#!/usr/bin/env bash
# Builds tests/consumer against the runtime by add_subdirectory, then by install + find_package.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S "$root/tests/consumer" -B "$work/sub" -DHEAVEKIT_RUNTIME_SOURCE="$root/src/runtime" \
      -DHEAVEKIT_TABLES_DIR="$root/tables" > /dev/null
cmake --build "$work/sub" > /dev/null
"$work/sub/consumer"
cmake -S "$root/src/runtime" -B "$work/rt" -DCMAKE_INSTALL_PREFIX="$work/prefix" > /dev/null
cmake --install "$work/rt" > /dev/null
cmake -S "$root/tests/consumer" -B "$work/pkg" -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DHEAVEKIT_TABLES_DIR="$root/tables" > /dev/null
cmake --build "$work/pkg" > /dev/null
"$work/pkg/consumer"
echo "2 passed, 0 failed"
