#!/usr/bin/env bash
# Configures and builds the libFuzzer targets with clang in their own build directory.
#   tests/fuzz/build_fuzz.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
build=$2
if ! command -v clang >/dev/null || ! command -v clang++ >/dev/null; then
  echo "fuzz_build: clang is not installed; tools/bootstrap.sh installs it (packages clang and libfuzzer-14-dev)" >&2
  exit 1
fi
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
    clang++ -x c++ -fsanitize=fuzzer -o /dev/null - 2>/dev/null; then
  echo "fuzz_build: clang cannot link libFuzzer; tools/bootstrap.sh installs it (package libfuzzer-14-dev)" >&2
  exit 1
fi
CC=clang CXX=clang++ cmake -S "$src" -B "$build" -DVIGO_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j2
