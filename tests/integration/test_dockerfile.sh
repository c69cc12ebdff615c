#!/usr/bin/env bash
# What can be checked of the Dockerfile without a Docker engine: it runs the same install
# script as `make deps`, every file it copies exists after a build, the runtime packages of the
# install script cover every shared library the mmsim binary loads, and the image is set up as
# issue 7 asks (bookworm-slim, non-root, EXPOSE 8080, HEALTHCHECK on /healthz, entrypoint).
set -euo pipefail
mmsim=$1
cd "$(dirname "$0")/../.."
fail() { echo "FAIL test_dockerfile: $*"; exit 1; }

grep -q '^FROM debian:bookworm-slim AS build' Dockerfile || fail "build stage is not debian:bookworm-slim"
[ "$(grep -c '^FROM debian:bookworm-slim' Dockerfile)" -ge 2 ] || fail "not a multi-stage bookworm-slim build"
grep -q 'RUN bash scripts/install-deps.sh$' Dockerfile || fail "build stage does not run scripts/install-deps.sh"
grep -q 'install-deps.sh --runtime' Dockerfile || fail "runtime stage does not use install-deps.sh --runtime"
grep -q 'install-deps.sh' Makefile || fail "the Makefile does not use the same install script"
grep -q '^USER mmsim' Dockerfile || fail "no non-root USER"
grep -q '^EXPOSE 8080' Dockerfile || fail "no EXPOSE 8080"
sed -e ':a' -e '/\\$/N; s/\\\n//; ta' Dockerfile | grep -q '^HEALTHCHECK.*/healthz' || fail "no HEALTHCHECK on /healthz"
grep -q '^ENTRYPOINT \["mmsim", "serve", "--bind", "0.0.0.0"' Dockerfile || fail "entrypoint is not mmsim serve --bind 0.0.0.0"

# the image serves every shipped scenario: the robot files they name by plain name are found in
# robots/ beside scenarios/ (codec_robots_dir), so both are copied into the image's working dir
for d in scenarios robots; do
  grep -q "^COPY --from=build /src/$d $d\$" Dockerfile || fail "the runtime image lacks $d/"
done
named=$(grep -rhoE '"robot": *"[^"/]+"' scenarios | sed -E 's/.*"([^"]+)"$/\1/' | sort -u)
for r in $named; do
  [ -f "robots/$r" ] || [ -f "robots/$r.json" ] || fail "a shipped scenario names robot '$r', not in robots/"
done

# every COPY source exists (build-context paths, and /src/... paths of the build stage)
while read -r src; do
  p=${src#/src/}
  [ "$p" = build/mmsim ] && p=$mmsim   # the build stage's output: the binary under test
  [ -e "$p" ] || fail "COPY source '$src' does not exist"
done < <(awk '/^COPY/ { for (i = 2; i < NF; i++) if ($i !~ /^--/) print $i }' Dockerfile)

# the runtime packages carry every library the binary needs (libc6 etc. are in the base image)
runtime=$(bash scripts/install-deps.sh --print-runtime | tr "\n" " ")
base="libc6 libgcc-s1 libstdc++6 libzstd1 libssl3 zlib1g libcap2 libgfortran5 libquadmath0 libgcc1"
# shellcheck disable=SC2086
deps=$(apt-cache depends --recurse --no-recommends --no-suggests --no-enhances $runtime 2>/dev/null || true)
for lib in $(ldd "$mmsim" | awk '$3 ~ /^\// {print $3}'); do
  real=$(readlink -f "$lib")
  pkg=$(dpkg -S "$real" 2>/dev/null || dpkg -S "/usr$real" 2>/dev/null || dpkg -S "${real#/usr}" 2>/dev/null || true)
  pkg=${pkg%%:*}
  [ -n "$pkg" ] || continue   # alternatives (libblas.so.3 -> openblas) resolve through their owner below
  echo " $runtime $base " | grep -q " $pkg " || {
    # a library pulled in by a runtime package's own dependencies is fine
    grep -qE "^ *\|?Depends: $pkg\$|^$pkg\$" <<<"$deps" || fail "library $lib (package $pkg) is not covered by install-deps.sh --runtime"
  }
done
# OpenBLAS comes from its serial build (the Makefile's RPATH), LAPACKE's liblapack and libblas too:
# the pthread build would start a spinning worker thread at load
# (ldd's output read whole first: grep -q would end the pipe early, and pipefail count ldd's SIGPIPE)
loaded=$(ldd "$mmsim")
for lib in libopenblas.so.0 liblapack.so.3 libblas.so.3; do
  grep -q "$lib => .*/openblas-serial/$lib" <<<"$loaded" || fail "$lib is not loaded from openblas-serial: $(grep "$lib" <<<"$loaded")"
done
echo "PASS test_dockerfile"
