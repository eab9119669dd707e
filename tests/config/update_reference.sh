#!/bin/sh
# Regenerates docs/config.md from the schema: tests/config/update_reference.sh [BUILDDIR]
# (the same as `ninja -C BUILDDIR update-config-reference`).
set -e
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$top/build}
ninja -C "$build" tests/config/config_reference
"$build/tests/config/config_reference" "$top/docs/config.md"
echo "wrote $top/docs/config.md"
