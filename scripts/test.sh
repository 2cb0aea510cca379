#!/usr/bin/env bash
# The test command: installs what is missing, builds (Release by default) and
# runs the whole CTest suite.  scripts/test.sh [PRESET]  (release | debug | asan)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-release}"
"$root/scripts/setup.sh" "$preset"
cd "$root"
ctest --preset "$preset" --parallel "$(nproc)"
