#!/bin/sh
# The installed package, as a user gets it: cmake --install into a temporary prefix, then
#  - the layout: headers under include/valvesim/ (without sim's Bullet internals), the data
#    under share/valvesim/, the CMake package and the pkg-config module;
#  - the installed valvesim finds its data beside itself, with neither the source tree's data
#    nor VALVESIM_DATA_DIR (run from /, with the source tree's default hidden by the check
#    that scenario.resolved.json names the installed schema);
#  - VALVESIM_DATA_DIR wins over it;
#  - a consumer project (tests/consumer) builds with find_package(valvesim) and runs an episode
#    with its own controller; the same program built from pkg-config gives the same line.
# usage: install_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$tmp/install.log"
for f in include/valvesim/core/end_effector_controller.hpp include/valvesim/sim/simulation.hpp \
         include/valvesim/scenarios/scenario_io.hpp include/valvesim/vision/renderer.hpp \
         bin/valvesim share/valvesim/assets/panel_template.png \
         share/valvesim/scenarios/valvesim.schema.json share/valvesim/scenarios/nominal.json \
         share/valvesim/scenarios/demos/demo_00.csv share/valvesim/scenarios/suite/nominal.json; do
  [ -e "$prefix/$f" ] || fail "missing $f"
done
for f in include/valvesim/sim/world_impl.hpp include/valvesim/sim/bullet_world.hpp; do
  [ ! -e "$prefix/$f" ] || fail "$f is installed: Bullet would leak into the public headers"
done
config=$(find "$prefix" -name valvesimConfig.cmake)
pc=$(find "$prefix" -name valvesim.pc)
[ -n "$config" ] && [ -n "$pc" ] || fail "no valvesimConfig.cmake or valvesim.pc"

# The installed executable's data is its own.
schema=$prefix/share/valvesim/scenarios/valvesim.schema.json
(cd / && env -u VALVESIM_DATA_DIR "$prefix/bin/valvesim" run --mode passive --no-progress \
   --set sim/duration_s=1 --set camera/mode=model -o "$tmp/passive" > "$tmp/passive.log") ||
  fail "the installed valvesim did not run its own nominal scenario: $(cat "$tmp/passive.log")"
grep -q "\"\\\$schema\": \"$schema\"" "$tmp/passive/scenario.resolved.json" ||
  fail "the installed valvesim did not take its data from $prefix/share/valvesim"
mkdir -p "$tmp/data/scenarios"
cp "$schema" "$src/scenarios/nominal.json" "$tmp/data/scenarios/"
VALVESIM_DATA_DIR=$tmp/data "$prefix/bin/valvesim" validate "$tmp/data/scenarios/nominal.json" \
  > "$tmp/env.log" 2>&1 && fail "VALVESIM_DATA_DIR was not used (its folder has no demos/)"
grep -q "$tmp/data/scenarios/demos/demo_00.csv" "$tmp/env.log" ||
  fail "VALVESIM_DATA_DIR: unexpected message: $(cat "$tmp/env.log")"

# A consumer project with its own controller, through the CMake package ...
cmake -S "$src/tests/consumer" -B "$tmp/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/consumer_configure.log" ||
  fail "configuring the consumer: $(cat "$tmp/consumer_configure.log")"
cmake --build "$tmp/consumer" > "$tmp/consumer_build.log" ||
  fail "building the consumer: $(cat "$tmp/consumer_build.log")"
line=$("$tmp/consumer/consumer") || fail "the consumer failed: $line"
echo "consumer (CMake package): $line"
case "$line" in
  steps=0\ *) fail "the consumer's controller was never stepped" ;;
  steps=*\ resets=[1-9]*\ outcome=turned\ success=1\ *) ;;
  *) fail "unexpected consumer output: $line" ;;
esac

# ... and through pkg-config: the same program, the same episode.
pc_dir=$(dirname "$pc")
datadir=$(PKG_CONFIG_PATH=$pc_dir pkg-config --variable=datadir valvesim)
[ "$(realpath "$datadir")" = "$(realpath "$prefix/share/valvesim")" ] ||
  fail "pkg-config datadir $datadir is not the installed one"
# shellcheck disable=SC2046
g++ -std=c++20 -O2 "-DVALVESIM_DATA_DIR=\"$datadir\"" "$src/tests/consumer/consumer.cpp" \
  $(PKG_CONFIG_PATH=$pc_dir pkg-config --cflags --libs valvesim) -o "$tmp/consumer_pc" ||
  fail "building the consumer with pkg-config"
line_pc=$("$tmp/consumer_pc") || fail "the pkg-config consumer failed: $line_pc"
echo "consumer (pkg-config): $line_pc"
[ "$line" = "$line_pc" ] || fail "the two builds ran different episodes"
echo "install_test: ok"
