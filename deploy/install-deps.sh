#!/usr/bin/env bash
# Installs the Debian 12 packages that building, testing and the demo of lcplan need, and the npm
# packages the deployment checks (deploy/check/) and the browser test (tests/web/) run with, each
# pinned by its package-lock.json.
# Idempotent: does nothing (and needs no network) when everything is already present.
# Used by `make test`, `make demo`, CI and the Dockerfile (`--build-only`: what a build needs).
#
# Usage: deploy/install-deps.sh [--build-only | --fuzz] [--list]   (--fuzz: also clang and
# libFuzzer, for `make fuzz`; `make test` never needs them; --list: print the Debian packages of
# that set, one a line, and install nothing: tests/deploy/image_packages_test.py reads it)
set -euo pipefail

BUILD_ONLY=0
FUZZ=0
LIST=0
for arg in "$@"; do
  case "$arg" in
    --build-only) BUILD_ONLY=1 ;;
    --fuzz) FUZZ=1 ;;
    --list) LIST=1 ;;
    *) echo "usage: $0 [--build-only | --fuzz] [--list]" >&2; exit 2 ;;
  esac
done
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

PACKAGES=(
  build-essential cmake ninja-build pkg-config curl
  protobuf-compiler libprotobuf-dev protobuf-compiler-grpc libgrpc++-dev grpc-proto
  libeigen3-dev libabsl-dev libssl-dev zlib1g-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  prometheus-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libspdlog-dev libfmt-dev
  # yaml-cpp: robot files and lcplan experiment configs; nlohmann-json: experiment result lines.
  libyaml-cpp-dev nlohmann-json3-dev
  # cairo draws every picture (core/image); fonts-dejavu-core is the face its text asks for.
  libcairo2-dev fonts-dejavu-core
  # libpng reads PNG occupancy images (core/mapfile: ROS map_server maps, plain images).
  libpng-dev
  # cpp-httplib serves `lcplan web`'s page and JSON API (client/web/).
  libcpp-httplib-dev
  # python3-grpc-tools imports pkg_resources without depending on the package that has it.
  python3-grpcio python3-grpc-tools python3-pkg-resources
)
# Only the tests and the deployment checks need these: certificates for the TLS tests (openssl),
# promtool (prometheus), node + npm for the manifest checks in deploy/check/ (Debian's nodejs and
# npm, unless a node >= 18 with npm is installed already, e.g. from another repository, whose
# nodejs package conflicts with Debian's npm).
TEST_PACKAGES=(openssl prometheus)
# `lcplan experiment report`'s figures (/usr/bin/python3 with matplotlib) and the check that
# ompl_benchmark_statistics reads the experiment's OMPL benchmark log.
TEST_PACKAGES+=(python3-matplotlib ompl-demos)
# xmllint: the drive test checks that `lcplan drive --svg` writes well-formed XML.
TEST_PACKAGES+=(libxml2-utils)
# chromium: the browser test of `lcplan web` (tests/web/, headless, driven by playwright-core).
TEST_PACKAGES+=(chromium)
node_major="$(node -p 'process.versions.node.split(".")[0]' 2>/dev/null || echo 0)"
if ! command -v npm >/dev/null || [ "$node_major" -lt 18 ]; then TEST_PACKAGES+=(nodejs npm); fi
if [ "$BUILD_ONLY" -eq 0 ]; then PACKAGES+=("${TEST_PACKAGES[@]}"); fi
# `make fuzz`: clang 14 with its sanitizer and libFuzzer runtimes.
if [ "$FUZZ" -eq 1 ]; then PACKAGES+=(clang-14 libclang-rt-14-dev); fi

if [ "$LIST" -eq 1 ]; then
  printf '%s\n' "${PACKAGES[@]}"
  exit 0
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The npm packages of the manifest checks (deploy/check/) and of the browser test (tests/web/),
# exactly as their package-lock.json files pin them; reinstalled only when a lock file changed
# since the last install.
if [ "$BUILD_ONLY" -eq 0 ]; then
  for dir in "$ROOT/deploy/check" "$ROOT/tests/web"; do
    [ -f "$dir/package-lock.json" ] || continue
    stamp="$dir/node_modules/.package-lock.json"
    if [ ! -f "$stamp" ] || [ "$dir/package-lock.json" -nt "$stamp" ]; then
      echo "install-deps: npm ci in ${dir#"$ROOT"/}" >&2
      (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    fi
  done
fi
