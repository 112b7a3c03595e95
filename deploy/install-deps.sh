#!/usr/bin/env bash
# Installs the Debian 12 packages that building, testing and the demo of lcplan need.
# Idempotent: does nothing (and needs no network) when every package is already present.
# Used by `make test`, `make demo`, CI and the Dockerfile.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config curl
  protobuf-compiler libprotobuf-dev protobuf-compiler-grpc libgrpc++-dev grpc-proto
  libeigen3-dev libabsl-dev libssl-dev zlib1g-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  prometheus-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libspdlog-dev libfmt-dev
  libpng-dev
  # python3-grpc-tools imports pkg_resources without depending on the package that has it.
  python3-grpcio python3-grpc-tools python3-pkg-resources
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
