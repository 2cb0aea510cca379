#!/usr/bin/env bash
# The speed report: real-time factors of the nominal and perturbed scenarios (rendered, with the
# detection model, physics only), per-stage costs and sweep throughput, beside a bare Bullet
# floor and an llvmpipe render floor measured in the same run (scripts/bench.py). Builds the
# Release tree first if it is missing. Arguments go to bench.py: --runs N, --no-sweep, -o DIR.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ ! -x "$root/build/release/bench/floor_bullet_bench" ]]; then
  "$root/scripts/setup.sh" release
fi
exec python3 "$root/scripts/bench.py" "$@"
