#!/usr/bin/env bash
# Installs the Debian 12 packages ViGO bench needs (idempotent; uses apt-get as root, or
# sudo when run as a user), then configures and builds with every core.
#
#   tools/bootstrap.sh                 # Release build in build/
#   VIGO_BUILD_DIR=build-asan VIGO_CMAKE_ARGS="-DVIGO_SANITIZE=ON" tools/bootstrap.sh
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libmujoco-dev libqhull-dev libosmesa6-dev
  libeigen3-dev libopencv-dev libyaml-cpp-dev libsqlite3-dev sqlite3
  liblbfgs-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev clang clang-format libfuzzer-14-dev llvm-14
  python3 python3-matplotlib python3-jinja2 python3-pil chromium
  munge slurmctld slurmd slurm-client
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then
    SUDO=()
  elif command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo)
  else
    echo "bootstrap: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
  "${SUDO[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir=${VIGO_BUILD_DIR:-build}
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${VIGO_CMAKE_ARGS:-}
cmake --build "$build_dir" -j"$(nproc)"
echo "bootstrap: built in $build_dir"
