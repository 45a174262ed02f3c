#!/usr/bin/env bash
# Set up (tools/setup.sh) and build flexrom into build/ (Release, Ninja). Idempotent and quick
# when everything is in place.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/setup.sh"
werror=OFF
[[ -n "${CI:-}" ]] && werror=ON
cmake -S "$here" -B "$here/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLEXROM_WERROR=$werror >"$here/build.cmake.log" 2>&1 ||
  { cat "$here/build.cmake.log"; exit 1; }
ninja -C "$here/build" "$@"
