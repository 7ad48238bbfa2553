#!/usr/bin/env bash
# Installs the Debian packages octex builds with, only those that are missing.
# Idempotent: a quick no-op when everything is present. apt-get as root, sudo otherwise.
set -euo pipefail

packages=(
  cmake ninja-build g++ make pkg-config
  libopenimageio-dev openimageio-tools libopenexr-dev
  libtinygltf-dev libstb-dev nlohmann-json3-dev
  libosd-dev libembree-dev libtbb-dev libtinyobjloader-dev
  libcli11-dev libzstd-dev libxxhash-dev libimath-dev
  libeigen3-dev
  libgtest-dev libbenchmark-dev
  clang-format
  clang-14 libclang-rt-14-dev
)
# clang-format: make format / make lint and ctest's cli.format_lint. .clang-format was tuned
# with version 14, which is Debian 12's; scripts/format.sh refuses another major version.
# clang-14, libclang-rt-14-dev: make fuzz-smoke (libFuzzer and the sanitizers' runtimes, tests/fuzz).

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "octex: installing missing packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "octex: error: need root or sudo to install: ${missing[*]}" >&2
  exit 3
fi

export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
