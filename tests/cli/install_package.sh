#!/usr/bin/env bash
# The installed package works: `cmake --install` of the built tree into a
# temporary prefix, then a tiny consumer project that finds it with
# find_package(octex CONFIG REQUIRED), links octex::octex, round-trips a tree
# through writeOct/readOct in memory, and the installed tools are there.
# Usage: bash tests/cli/install_package.sh BIN_DIR   (from the project root;
# BIN_DIR is BUILD/bin of a built tree)
set -euo pipefail

BIN=${1:?usage: install_package.sh BIN_DIR}
BUILD=$(cd "$BIN/.." && pwd)
[[ -f $BUILD/CMakeCache.txt ]] || { echo "FAIL: $BUILD is not a CMake build folder" >&2; exit 1; }

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
PREFIX="$TMP/prefix"

# cache VAR: a value from the build's CMakeCache.txt (empty when unset).
cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" | head -n1; }
BUILD_TYPE=$(cache CMAKE_BUILD_TYPE)
SANITIZE=$(cache OCTEX_SANITIZE)
CXX_COMPILER=$(cache CMAKE_CXX_COMPILER)
if command -v ninja >/dev/null 2>&1; then GENERATOR=Ninja; else GENERATOR="Unix Makefiles"; fi

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# 1. Install.
cmake --install "$BUILD" --prefix "$PREFIX" >"$TMP/install.log" 2>&1 ||
    { cat "$TMP/install.log" >&2; echo "FAIL: cmake --install $BUILD failed" >&2; exit 1; }

# 2. The tools, headers and package files are where they belong.
for tool in oct-info; do
    [[ -x $PREFIX/bin/$tool ]] || fail "installed tool $PREFIX/bin/$tool is missing"
done
for f in octex/octree.h octex/oct_file.h octex/stream.h octex/version.h; do
    [[ -f $PREFIX/include/$f ]] || fail "installed header include/$f is missing"
done
config=$(find "$PREFIX" -name octexConfig.cmake -print -quit)
[[ -n $config ]] || fail "octexConfig.cmake is not installed"
if [[ -x $PREFIX/bin/oct-info ]]; then
    "$PREFIX/bin/oct-info" --version >"$TMP/version.out" 2>&1 ||
        fail "installed oct-info --version failed: $(cat "$TMP/version.out")"
fi

# 3. A consumer project built against the installed package only.
SRC="$TMP/consumer"
mkdir -p "$SRC"
cat >"$SRC/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.16)
project(octex_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(octex CONFIG REQUIRED)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE octex::octex)
EOF
cat >"$SRC/main.cpp" <<'EOF'
// Builds a 2-leaf tree, writes it to memory as .oct, reads it back, compares.
#include <octex/octree.h>
#include <octex/oct_file.h>
#include <octex/version.h>

#include <cstdio>
#include <vector>

int main() {
    const octex::ChannelLayout layout;  // 3 x u8 sRGB base colour
    const octex::RootCube root;         // the unit cube
    std::vector<octex::LeafSample> samples(2);
    samples[0].cell = octex::CellCoord{1, 0, 0, 0};
    samples[0].value = {255, 0, 0};
    samples[1].cell = octex::CellCoord{2, 3, 3, 3};
    samples[1].value = {0, 128, 255};
    samples[1].normalFlags = octex::kNormalPosZ;

    auto built = octex::buildOctree(layout, root, 2, samples);
    if (!built) {
        std::fprintf(stderr, "buildOctree: %s\n", built.status().message().c_str());
        return 1;
    }
    const octex::Octree& tree = built.value();
    if (tree.leafCount() != 2) {
        std::fprintf(stderr, "expected 2 leaves, got %zu\n", tree.leafCount());
        return 1;
    }

    octex::MemoryOutputStream out;
    if (auto st = octex::writeOct(out, tree, "{\"consumer\": true}"); !st) {
        std::fprintf(stderr, "writeOct: %s\n", st.message().c_str());
        return 1;
    }
    octex::MemoryInputStream in(out.bytes());
    auto read = octex::readOct(in);
    if (!read) {
        std::fprintf(stderr, "readOct: %s\n", read.status().message().c_str());
        return 1;
    }
    if (read->tree != tree) {
        std::fprintf(stderr, "the tree read back differs from the one written\n");
        return 1;
    }
    std::printf("octex %s: %zu bytes round-tripped\n", OCTEX_VERSION_STRING, out.bytes().size());
    return 0;
}
EOF

args=(-S "$SRC" -B "$TMP/consumer-build" -G "$GENERATOR" -DCMAKE_PREFIX_PATH="$PREFIX")
[[ -n $BUILD_TYPE ]] && args+=(-DCMAKE_BUILD_TYPE="$BUILD_TYPE")
[[ -n $CXX_COMPILER ]] && args+=(-DCMAKE_CXX_COMPILER="$CXX_COMPILER")
# A sanitized build installs sanitized static libraries: link the consumer the same way.
if [[ -n $SANITIZE ]]; then
    args+=(-DCMAKE_CXX_FLAGS="-fsanitize=$SANITIZE -fno-omit-frame-pointer"
           -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=$SANITIZE")
fi
if ! cmake "${args[@]}" >"$TMP/configure.log" 2>&1; then
    cat "$TMP/configure.log" >&2
    echo "FAIL: the consumer project does not configure against the installed package" >&2
    exit 1
fi
# It must have found the package just installed, not another one.
found=$(sed -n 's/^octex_DIR:[A-Z]*=//p' "$TMP/consumer-build/CMakeCache.txt")
[[ $found == "$PREFIX"/* ]] || fail "find_package(octex) found '$found', not the package in $PREFIX"

if ! cmake --build "$TMP/consumer-build" >"$TMP/build.log" 2>&1; then
    cat "$TMP/build.log" >&2
    echo "FAIL: the consumer project does not build against the installed package" >&2
    exit 1
fi
if "$TMP/consumer-build/app" >"$TMP/app.out" 2>&1; then
    cat "$TMP/app.out"
else
    fail "the consumer app failed: $(cat "$TMP/app.out")"
fi

if ((failures > 0)); then
    echo "install_package: $failures failure(s)" >&2
    exit 1
fi
echo "install_package: ok"
