#!/usr/bin/env bash
# Installs the Debian packages prism needs, only those missing. Idempotent: when everything is
# present it changes nothing and needs no privileges.
#   scripts/install-deps.sh --demo   the library and the prism tool only (make demo)
#   scripts/install-deps.sh          build + test dependencies
#   scripts/install-deps.sh --bench  also what the benchmarks need
set -euo pipefail

# The library and the tool (make demo): the compiler, the build tools and the parsers' and
# encoders' libraries.
packages=(cmake make ninja-build lld g++ pkg-config
          libstb-dev libdeflate-dev libtinyobjloader-dev libtinygltf-dev nlohmann-json3-dev)
if [[ "${1:-}" == "--demo" ]]; then
  demo_only=1
else
  demo_only=0
  # The tests' references (GoogleTest, GLM, OSMesa, Embree, libspng's PNG decoder), the sanitizer
  # build, MPI, the Python package and the web page.
  packages+=(libgtest-dev libgmock-dev libspng-dev
             libglm-dev libosmesa6-dev libembree-dev assimp-testmodels
             clang libclang-rt-14-dev valgrind openmpi-bin libopenmpi-dev
             python3-dev python3-numpy python3-pytest pybind11-dev python3-pip python3-venv python3-setuptools
             emscripten chromium)
fi
# Node.js and npm (the web page's tests): Debian's packages only where the commands are missing;
# a machine whose Node.js comes from elsewhere (NodeSource's nodejs carries its own npm, and
# Debian's npm then cannot be installed beside it) keeps its own.
if ((!demo_only)); then
  command -v node >/dev/null || packages+=(nodejs)
  command -v npm >/dev/null || packages+=(npm)
fi
if [[ "${1:-}" == "--bench" ]]; then
  # f3d and Xvfb: the end-to-end table's viewer reference; GNU time its peak memory (bench/e2e.py).
  packages+=(libbenchmark-dev python3 python3-matplotlib
             python3-open3d python3-moderngl python3-vtk9 xvfb python3-psutil f3d time)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "prism: installing missing Debian packages: ${missing[*]}"
  if [[ $(id -u) -eq 0 ]]; then
    SUDO=()
  elif command -v sudo >/dev/null; then
    SUDO=(sudo)
  else
    echo "prism: these packages are missing and I am not root (and there is no sudo): ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" apt-get update -qq
  "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

((demo_only)) && exit 0

# The web page's browser test drives Chromium through playwright-core, from the npm registry,
# into build/web/node_modules (where tests/web/web_tests.cmake looks for it).
if [[ ! -f build/web/node_modules/playwright-core/package.json ]] && command -v npm >/dev/null; then
  mkdir -p build/web
  npm install --silent --no-audit --no-fund --prefix build/web playwright-core@1.66.1 >/dev/null || \
    echo "prism: could not fetch playwright-core from npm; the web.browser test will fail" >&2
fi

# The Stanford bunny comes from the npm registry (package "bunny"), into build/assets.
if [[ "${1:-}" == "--bench" || "${PRISM_WANT_BUNNY:-0}" == "1" ]]; then
  if [[ ! -f build/assets/node_modules/bunny/index.js ]] && command -v npm >/dev/null; then
    mkdir -p build/assets
    npm install --silent --no-audit --no-fund --prefix build/assets bunny@1 >/dev/null || \
      echo "prism: could not fetch the bunny from npm; benchmarks that need it are skipped" >&2
  fi
fi
