#!/usr/bin/env bash
# Installs the test tools that are not Debian packages into DIR (default
# build/test-tools): the Khronos glTF-Validator, npm package gltf-validator at a
# pinned version, which oct2atlas's tests run on the glTF files it writes.
# Idempotent: a no-op when the package is there. Where node or npm is missing,
# or the registry cannot be reached, it says so on one line and exits 0: those
# tests then skip the validator with a message.
# Usage: scripts/install-test-tools.sh [DIR]
set -uo pipefail
dir=${1:-build/test-tools}
version=2.0.0-dev.3.10
package="$dir/node_modules/gltf-validator"
if [ -f "$package/package.json" ] && grep -q "\"version\": \"$version\"" "$package/package.json"; then
  exit 0
fi
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "octex: no node/npm: the glTF-Validator is not installed (oct2atlas's tests skip it)" >&2
  exit 0
fi
mkdir -p "$dir"
if ! timeout 300 npm install --prefix "$dir" --no-audit --no-fund --silent "gltf-validator@$version" >"$dir/npm.log" 2>&1; then
  echo "octex: npm could not install gltf-validator@$version (see $dir/npm.log): oct2atlas's tests skip it" >&2
fi
exit 0
