#!/usr/bin/env bash
# Installs the Debian packages cdcr needs to build and test. Idempotent: prints nothing
# and exits 0 when everything is already there. Needs root (or sudo) only to install.
set -euo pipefail

PACKAGES=(
  g++ cmake make                    # toolchain
  clang-format clang-tidy           # format and static checks (make format-check, make tidy)
  ccache                            # compiler cache (rebuilds, fresh clones)
  libeigen3-dev                     # linear algebra
  libboost-dev                      # Boost.Odeint (header-only)
  libyaml-cpp-dev                   # robot and scenario files
  libcli11-dev                      # command line
  nlohmann-json3-dev                # JSON output
  libfmt-dev                        # formatting
  libgtest-dev libbenchmark-dev     # tests and benchmarks
  libpagmo-dev                      # optimisers for controller tuning (PSO, CMA-ES, DE, NSGA-II)
  pybind11-dev                      # the Python module
  python3 python3-numpy             # the Python module's interpreter and arrays (/usr/bin/python3)
  python3-matplotlib python3-pil    # figures (PNG/PDF/SVG) and GIF animations
  python3-pytest                    # the Python tests
  python3-dask python3-distributed  # campaigns on a Dask cluster (python3 -m cdcr.campaign)
  clang-14 libclang-rt-14-dev       # libFuzzer: the fuzz targets (make fuzz, the smoke run of make test)
  chromium                          # headless browser for the 3D viewer's tests
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm for the viewer's npm packages; any node >= 18 will do (Debian's, or one
# already installed from elsewhere, which brings its own npm).
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  # One retry: a fresh machine's first apt-get update occasionally fails on a mirror hiccup.
  $SUDO apt-get update -qq || { sleep 5; $SUDO apt-get update -qq; }
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The viewer's npm packages (three.js; esbuild and playwright-core for the build and the
# browser tests), exactly as in viewer/package-lock.json, into viewer/node_modules.
VIEWER="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/viewer"
if [ ! -f "$VIEWER/node_modules/.package-lock.json" ] || [ "$VIEWER/package-lock.json" -nt "$VIEWER/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in viewer/" >&2
  (cd "$VIEWER" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
