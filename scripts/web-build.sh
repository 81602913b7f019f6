#!/usr/bin/env bash
# Builds the learners' web page (web/) with emscripten: the library compiled to WebAssembly and
# the static page, into BUILD/dist. With a second argument, the finished page is copied there
# too (make web: web/dist). Exit status 77 (a CTest skip) when emscripten is not installed.
#   scripts/web-build.sh [BUILD [COPY_TO]]      (default BUILD: build/web)
# Emscripten's system libraries (libc, libc++ and libc++abi with WebAssembly exceptions,
# embind...) come prebuilt in Debian's read-only cache (/usr/share/emscripten/cache), so nothing
# of emscripten's own is compiled: a cold build compiles prism's sources only (docs/WEB.md).
set -euo pipefail
build=${1:-build/web}
copy=${2:-}
src=$(cd "$(dirname "$0")/.." && pwd)
if ! command -v emcmake >/dev/null || ! command -v emcc >/dev/null; then
  echo "prism: skipped: emscripten (emcc, emcmake) is not installed; scripts/install-deps.sh installs it" >&2
  exit 77
fi
mkdir -p "$build"
build=$(cd "$build" && pwd)
# Debian's emcc needs its JavaScript modules (acorn) from Debian's node path.
export NODE_PATH=${NODE_PATH:-/usr/share/nodejs}
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  emcmake cmake -S "$src/web" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" -j "${JOBS:-$(nproc)}"
if [[ -n "$copy" ]]; then
  rm -rf "$copy"
  cp -r "$build/dist" "$copy"
  echo "prism: the page is in $copy (serve it: cd $copy && python3 -m http.server, then open http://localhost:8000)"
fi
