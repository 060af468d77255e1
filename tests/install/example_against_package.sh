#!/bin/sh
# Installs the build into a fresh prefix, builds examples/ against the
# installed CMake package (find_package(clvr), clvr::clvr), runs it, and
# checks its image is byte for byte the installed CLI's render of the same
# settings; also that the README's C++ example is examples/render_volume.cpp.
#   example_against_package.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
test -f "$tmp/prefix/include/clvr/clvr.h"
test -x "$tmp/prefix/bin/clvr"
cmake -S "$src/examples" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
      >"$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/example" >"$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
# The example links the installed library, not the build tree's.
ldd "$tmp/example/render_volume" | grep -q "$tmp/prefix/.*libclvr.so" || { ldd "$tmp/example/render_volume"; exit 1; }
"$tmp/example/render_volume" "$tmp/api.png"
"$tmp/prefix/bin/clvr" render --demo --size 96x64 --orbit 40,25 --device-mem 64M -o "$tmp/cli.png" --quiet
cmp "$tmp/api.png" "$tmp/cli.png"
awk '/^## From C\+\+/{f=1} f&&/^```cpp/{p=1;next} p&&/^```/{exit} p' "$src/README.md" >"$tmp/readme.cpp"
diff "$tmp/readme.cpp" "$src/examples/render_volume.cpp"
echo "example built against $tmp/prefix, its image equals the CLI's"
