#!/usr/bin/env bash
# Runs one fuzz target over its corpus for a bounded number of executions; fails on any crash,
# sanitizer report, uncaught exception or hang (>10 s on one input). New inputs and crash
# artifacts go to WORK_DIR, never into the committed corpus.
#   tests/fuzz/run_fuzz.sh BINARY CORPUS_DIR WORK_DIR RUNS SECONDS [more libFuzzer flags]
set -euo pipefail
bin=$1 corpus=$2 work=$3 runs=$4 seconds=$5
shift 5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work/new" "$work/artifacts"
dict=()
case "$(basename "$bin")" in
  fuzz_store | fuzz_problems) ;;
  *) dict=(-dict="$here/yaml.dict") ;;
esac
exec "$bin" -runs="$runs" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/" "${dict[@]}" "$@" "$work/new" "$corpus"
