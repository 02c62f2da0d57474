#!/usr/bin/env bash
# Installs what mimik needs from Debian's packages, and only what is missing.
# Used by scripts/demo.sh and scripts/test.sh; safe to run again.
# --web also installs what the WebAssembly runtime and its browser test need
# (emscripten, chromium; scripts/test.sh --ci and --web pass it).
set -euo pipefail
web=0
for a in "$@"; do [ "$a" = "--web" ] && web=1; done

packages=(
  build-essential cmake ninja-build pkg-config   # toolchain
  libeigen3-dev            # dense/sparse linear algebra (FEM, geometry)
  libsuitesparse-dev       # CHOLMOD supernodal Cholesky (FEM solve)
  libopenblas0-pthread     # optimised BLAS behind CHOLMOD's supernodal factorisation
  libopenmesh-dev          # half-edge mesh + quadric decimation (adaptive triangulation)
  libnanoflann-dev         # k-d tree: nearest surface points for the face-template registration
  libtinygltf-dev          # glTF 2.0 export / scan import
  nlohmann-json3-dev       # JSON data files and configs
  libstb-dev               # PNG/JPEG reading (baker), PNG encoding (stb_image_write in mimik_png)
  libcli11-dev             # command-line parsing (mimik-bake)
  libopencv-imgproc-dev    # Canny edge detection
  libteem-dev              # NRRD volumes
  libnifti-dev             # NIfTI-1 volumes
  libgdcm-dev              # DICOM series
  zlib1g-dev               # deflate of mimik_png (zlib is loaded with OSMesa anyway)
  libssl-dev               # SHA-256 (libcrypto): input hashes of bakes, output hashes of batch results
  libosmesa6-dev           # headless rendering (mimik_render)
  libglfw3-dev libimgui-dev  # the interactive emotion editor
  doctest-dev              # unit tests
  xvfb xauth               # the editor's headless test
  parallel                 # GNU parallel: docs/batch.md's one-machine batch line (run by batch.docs)
  clang libclang-rt-14-dev # libFuzzer harness, sanitizers
)

if [ "$web" = 1 ]; then
  packages+=(
    emscripten             # C -> WebAssembly compiler (the runtime in a browser, docs/web.md)
    chromium               # headless browser for the web page's test (driven by playwright-core)
  )
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js + npm run the Khronos glTF-Validator; any install of them will do.
if ! command -v npm >/dev/null 2>&1; then missing+=(nodejs npm); fi

if ((${#missing[@]})); then
  echo "mimik: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Test data: a real clinical head CT (ProMED CT 0051 in InVesalius' examples,
# GPL-2, about 18 MB). Optional: the test that bakes it skips without it.
if ! dpkg-query -W -f='${Status}' invesalius-examples 2>/dev/null | grep -q "install ok installed"; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "mimik: installing invesalius-examples (test data: a clinical head CT)"
  if ((${#missing[@]} == 0)); then $SUDO apt-get update -qq || true; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends invesalius-examples || \
    echo "mimik: warning: could not install invesalius-examples; the clinical CT test will be skipped"
fi

# The npm tools, pinned in tools/package.json, installed into the source
# tree's tools/: the Khronos glTF validator, playwright-core (drives Debian's
# chromium; it never downloads a browser) and ws (the web page's WebSocket).
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tools_missing=0
for m in gltf-validator playwright-core ws; do
  [ -f "$here/tools/node_modules/$m/package.json" ] || tools_missing=1
done
if command -v npm >/dev/null 2>&1 && [ "$tools_missing" = 1 ]; then
  (cd "$here/tools" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error) || \
    echo "mimik: warning: could not install the npm tools; glTF validation and browser tests will be skipped"
fi
