#!/usr/bin/env bash
# The run command: installs what is missing, builds (Release) and runs a
# scenario (default: scenarios/nominal.json). Extra arguments go to
# `valvesim run`, e.g. scripts/run.sh scenarios/perturbed.json -o out/perturbed
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" release
cd "$root"
if (($# == 0)); then set -- scenarios/nominal.json -o out/nominal; fi
exec "$root/build/release/app/valvesim" run "$@"
