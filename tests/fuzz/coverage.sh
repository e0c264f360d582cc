#!/usr/bin/env bash
# Line coverage of the readers by the committed fuzz corpora: builds the libFuzzer targets with
# clang source-based coverage in their own build directory, replays each target over its
# corpus only (-runs=0: no new inputs), merges the profiles and prints `llvm-cov report` of the
# parser files (and, in OUT_DIR, the report of every file and the merged profile).
#   tests/fuzz/coverage.sh [SOURCE_DIR [BUILD_DIR [OUT_DIR]]]
#       defaults: the repository, build-cov, BUILD_DIR/coverage
# Needs clang, libfuzzer-14-dev and llvm-14 (llvm-profdata-14, llvm-cov-14; tools/bootstrap.sh
# installs them).
set -euo pipefail
src=$(cd "${1:-$(dirname "$0")/../..}" && pwd)
build=${2:-build-cov}
out=${3:-$build/coverage}
targets=(suite environment method sweep store problems)
# The readers: suite and environment, config and method files, sweep, results database,
# problem file.
parsers=(src/sim/scenario.cpp src/core/config.cpp src/runner/method_registry.cpp
  src/runner/sweep.cpp src/results/result_store.cpp src/planning/planning_problem.cpp)
for tool in clang++ llvm-profdata-14 llvm-cov-14; do
  if ! command -v "$tool" >/dev/null; then
    echo "fuzz_coverage: $tool is not installed; tools/bootstrap.sh installs it (packages clang, llvm-14)" >&2
    exit 1
  fi
done
cov_flags="-fprofile-instr-generate -fcoverage-mapping"
# Debug: no optimisation, so that every line maps; the fuzz build's sanitizers stay on.
CC=clang CXX=clang++ cmake -S "$src" -B "$build" -DVIGO_FUZZ=ON -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_FLAGS="$cov_flags" -DCMAKE_CXX_FLAGS="$cov_flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fprofile-instr-generate" >/dev/null
cmake --build "$build" -j2 --target "${targets[@]/#/fuzz_}"
rm -rf "$out"
mkdir -p "$out/profiles"
objects=()
for t in "${targets[@]}"; do
  bin=$build/tests/fuzz/fuzz_$t
  LLVM_PROFILE_FILE="$out/profiles/$t.profraw" "$bin" -runs=0 -rss_limit_mb=2048 \
    "$src/tests/fuzz/corpus/$t" >"$out/$t.log" 2>&1 ||
    { echo "fuzz_coverage: fuzz_$t failed on its corpus (see $out/$t.log)" >&2; exit 1; }
  objects+=(-object "$bin")
done
llvm-profdata-14 merge -sparse "$out"/profiles/*.profraw -o "$out/corpus.profdata"
# The first -object is the binary, the rest are its peers.
llvm-cov-14 report -instr-profile "$out/corpus.profdata" "${objects[@]:1}" \
  -ignore-filename-regex='/usr/|tests/fuzz/' >"$out/all_files.txt"
llvm-cov-14 report -instr-profile "$out/corpus.profdata" "${objects[@]:1}" \
  "${parsers[@]/#/$src/}" | tee "$out/parsers.txt"
