#!/bin/bash
# Builds the vsnet executable's own sources (engine/app/) with AddressSanitizer
# and UBSan, linked against BUILD's normal engine library, and runs the
# real-input GUI test against it. The GUI's use of freed Simulations (the
# Reset/Replan crash of issue 20) is the class of fault this catches; the
# engine itself is not instrumented (that needs a whole sanitizer build).
#   tests/gui/sanitized_gui.sh [BUILD]     (default: build; takes a few minutes)
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
out=$build/gui_sanitized
mkdir -p "$out"
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fPIE -std=c++20 -DBT_USE_DOUBLE_PRECISION
       -DVSNET_VERSION=\"0.1.0\" -I$build/include -isystem /usr/include/eigen3 -isystem /usr/include/bullet
       -isystem /usr/include/imgui -isystem /usr/include/stb"
objs=()
for f in "$src"/engine/app/*.cpp; do
  o=$out/$(basename "$f" .cpp).o
  c++ $flags -c "$f" -o "$o"
  objs+=("$o")
done
# the libraries of the normal link line, after its "-o ../vsnet"
cd "$build/engine"
libs=$(sed 's/^.*-o \.\.\/vsnet//' CMakeFiles/vsnet.dir/link.txt)
c++ -fsanitize=address,undefined "${objs[@]}" -o "$out/vsnet" $libs
echo "built $out/vsnet" >&2
# GL drivers leak by design: leaks off; any other report ends the GUI with an error
ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  VSNET_GUI_TEST_VSNET="$out/vsnet" "$build/tests/test_gui_input"
