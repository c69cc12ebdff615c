#!/usr/bin/env bash
# Installs what mmsim needs on Debian 12 (bookworm), as root; installs only what is missing.
# Used by `make deps` (and so by `make run`, `make test`) and by the Dockerfile.
#   install-deps.sh            build + test dependencies (default)
#   install-deps.sh --runtime  only the shared libraries the mmsim binary needs at run time
#   install-deps.sh --print-runtime   print that list and exit (the Dockerfile test reads it)
set -euo pipefail

build_pkgs=(build-essential pkg-config libwebsockets-dev libcjson-dev libsundials-dev
  liblapacke-dev libopenblas-dev libopenblas0-serial libcmocka-dev python3 python3-websockets python3-jsonschema
  clang libclang-rt-14-dev chromium nodejs npm ca-certificates
  libopenmpi-dev openmpi-bin libglpk-dev libnlopt-dev libsuitesparse-dev
  python3-setuptools python3-venv python3-pip python3-pytest python3-mypy python3-numpy python3-pandas)
runtime_pkgs=(libwebsockets17 libcjson1 libsundials-ida6 libsundials-nvecserial6
  libsundials-sunmatrix4 libsundials-sunlinsol3 liblapacke libopenblas0-pthread libopenblas0-serial ca-certificates
  libopenmpi3 libnlopt0 libklu1)

[ "${1:-}" = "--print-runtime" ] && { printf '%s\n' "${runtime_pkgs[@]}"; exit 0; }
pkgs=("${build_pkgs[@]}")
[ "${1:-}" = "--runtime" ] && pkgs=("${runtime_pkgs[@]}")

missing=()
for p in "${pkgs[@]}"; do
  # a command already on PATH counts as installed (e.g. a node from elsewhere)
  case "$p" in nodejs) command -v node >/dev/null && continue ;; npm) command -v npm >/dev/null && continue ;; esac
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then echo "install-deps: need root to install: ${missing[*]}" >&2; exit 1; fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# the viewer's plotting library and the browser-test driver come from npm (not copied into the repo)
if [ "${1:-}" != "--runtime" ]; then
  here=$(cd "$(dirname "$0")/.." && pwd)
  if [ ! -f "$here/web/node_modules/uplot/package.json" ] || [ ! -f "$here/web/node_modules/playwright-core/package.json" ]; then
    echo "install-deps: npm install in web/"
    (cd "$here/web" && npm install --no-audit --no-fund --loglevel=error)
  fi
fi
