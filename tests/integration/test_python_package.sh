#!/usr/bin/env bash
# clients/python as a package: installed offline into a fresh venv with the README's command
# (on a copy, so that setuptools' build/ and *.egg-info stay out of the source tree), mypy
# --strict on the package and its examples (against the installed package: py.typed), then the
# package's pytest suite (clients/python/tests: the examples included) with the venv's python
# against the real server and binary. Needs python3-venv, python3-pip, python3-setuptools,
# python3-pytest, python3-mypy (scripts/install-deps.sh).
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mmsim-pkg-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
cp -r "$root/clients/python" "$tmp/clients-python"
rm -rf "$tmp/clients-python/build" "$tmp/clients-python"/*.egg-info
/usr/bin/python3 -m venv --system-site-packages v
PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 v/bin/pip install -q --no-build-isolation ./clients-python
v/bin/pip show mmsim-client > show.txt; grep -q "^Name: mmsim-client" show.txt || { echo "FAIL: mmsim-client not installed"; exit 1; }
v/bin/python -c 'import mmsim_client, pathlib, sys
p = pathlib.Path(mmsim_client.__file__).resolve()
assert "site-packages" in p.parts, p
assert (p.parent / "py.typed").exists(), "py.typed not installed"
print("installed", mmsim_client.__version__, "at", p.parent)'
left=$(cd "$root/clients/python" && ls -d build *.egg-info 2>/dev/null || true)
[ -z "$left" ] || { echo "FAIL: the install left $left in clients/python"; exit 1; }
# mypy --strict: the package's source, and the examples against the installed package
/usr/bin/python3 -m mypy --strict --cache-dir "$tmp/mypy-src" "$root/clients/python/mmsim_client"
# the oldest Python the package declares (requires-python >= 3.9): typed as 3.9 sees it
/usr/bin/python3 -m mypy --strict --python-version 3.9 --cache-dir "$tmp/mypy-39" "$root/clients/python/mmsim_client"
v/bin/python -m mypy --strict --cache-dir "$tmp/mypy-inst" "$root/clients/python/examples"
MMSIM_CLIENT_INSTALLED=1 MMSIM="$mmsim" PYTHONDONTWRITEBYTECODE=1 \
  v/bin/python -m pytest -q -p no:cacheprovider "$root/clients/python/tests"
echo "python package: installed offline, mypy --strict clean, tests passed"
