#!/usr/bin/env bash
# The one list of Debian 12 packages rhizo builds, tests and runs with (the Dockerfile runs
# this script too; openssl: the service's TLS test makes its certificate with it).
# Idempotent; safe to run as root on a fresh machine. Waits for the dpkg lock instead of failing.
#   deploy/install-deps.sh          everything (core, server, client, tests, benchmarks)
#   deploy/install-deps.sh --core   only what the core library and its tests need
set -euo pipefail

core_packages=(
    build-essential cmake ninja-build pkg-config
    libeigen3-dev libtbb-dev
    libgtest-dev libgmock-dev libbenchmark-dev
)
service_packages=(
    libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler grpc-proto
    libsqlite3-dev sqlite3
    libcli11-dev nlohmann-json3-dev
    openssl
)
# The plot and export tests (tests/service/e2e/see_test.cpp): libxml2 reads the SVG, xmllint
# validates the RSML against its schema, headless Chromium renders a plot, VTK's own readers
# (python3-vtk9) read the .vtp/.pvd files and the screenshot back. About 3 minutes to install
# on a fresh Debian 12 (≈ 130 MB, chromium most of it).
test_packages=(
    libxml2-dev libxml2-utils chromium python3-vtk9
)

packages=("${core_packages[@]}")
if [[ "${1:-}" != "--core" ]]; then
    packages+=("${service_packages[@]}" "${test_packages[@]}")
fi

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
    echo "install-deps: all ${#packages[@]} packages already installed"
    exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=600 update
"${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
