#!/usr/bin/env bash
# Builds the libFuzzer targets (CMake preset "fuzz": clang, ASan + UBSan) and runs each one
# for SECONDS (default 25) on its corpus: the committed seeds in fuzz/corpus/<target>/ plus the
# shipped files that fit it. Stops at the first crash, leaving the input in build/fuzz/crashes/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]    targets: scenario override demonstration model
#                                            sweep detect (default: all)
# Only the named targets are built: detect needs the instrumented vision and core libraries
# (a long build), the others only the parsers. CI runs every target but detect for 25 s each
# (.ci/run); the long campaign (10 minutes per target, one at a time) is: scripts/fuzz.sh 600
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-25}"
shift || true
targets=("$@")
((${#targets[@]})) || targets=(scenario override demonstration model sweep detect)

cd "$root"
cmake --preset fuzz >/dev/null
cmake --build build/fuzz --parallel "$(nproc)" --target "${targets[@]/#/fuzz_}"

work="$root/build/fuzz/work"
mkdir -p "$work" "$root/build/fuzz/crashes"
seed_corpus() {  # target -> the shipped files that are inputs of its kind
  case "$1" in
    scenario) ls "$root"/scenarios/*.json | grep -v schema ;;
    demonstration) ls "$root"/scenarios/demos/*.csv ;;
    detect) echo "$root/assets/panel_template.png" ;;
    sweep) ls "$root"/sweeps/*.json ;;
  esac
}
# Deterministic across runs and threads: the image codecs' limits and the vision's threads.
export OPENCV_IO_MAX_IMAGE_PIXELS=$((1 << 24)) LP_NUM_THREADS=1
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for t in "${targets[@]}"; do
  bin="$root/build/fuzz/fuzz/fuzz_$t"
  [[ -x "$bin" ]] || { echo "fuzz: no target $t (not built)" >&2; status=1; continue; }
  corpus="$work/$t"
  mkdir -p "$corpus"
  cp -n "$root/fuzz/corpus/$t"/* "$corpus"/ 2>/dev/null || true
  for f in $(seed_corpus "$t"); do cp -n "$f" "$corpus/" ; done
  echo "fuzz: $t for ${seconds} s" >&2
  if ! "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=262144 \
      -artifact_prefix="$root/build/fuzz/crashes/$t-" -print_final_stats=1 "$corpus" \
      >"$work/$t.log" 2>&1; then
    echo "fuzz: $t FOUND A CRASH (build/fuzz/crashes/$t-*); the log:" >&2
    tail -40 "$work/$t.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t.log" | tr '\n' ' ' >&2
    echo >&2
  fi
done
if ((status == 0)); then
  echo "fuzz: ${#targets[@]} passed, 0 failed" >&2
else
  echo "fuzz: some targets failed" >&2
fi
exit "$status"
