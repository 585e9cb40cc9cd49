#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each for
# FUZZ_SECONDS (default 60) from a copy of its committed seed corpus (tests/fuzz/corpus/),
# printing executions and coverage. A crash, a sanitizer report or a trap fails the run,
# leaving the input in build-fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEAVEKIT_FUZZ=ON \
  -DHEAVEKIT_TESTS=OFF -DHEAVEKIT_BENCHMARKS=OFF > /dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzz_all > /dev/null
mkdir -p build-fuzz/artifacts
for target in fuzz_sweep_config fuzz_csv fuzz_coefficients fuzz_runtime; do
  work=build-fuzz/corpus/$target
  rm -rf "$work" && mkdir -p "$work" && cp tests/fuzz/corpus/$target/* "$work/"
  log=build-fuzz/$target.log
  if ! build-fuzz/bin/$target "$work" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/$target- > "$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz: $target FAILED (log: $log)"
    exit 1
  fi
  runs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  cov=$(awk '/DONE/ {for (i = 1; i < NF; ++i) if ($i == "cov:") print $(i + 1)}' "$log")
  features=$(awk '/DONE/ {for (i = 1; i < NF; ++i) if ($i == "ft:") print $(i + 1)}' "$log")
  echo "fuzz: $target: $runs executions in ${seconds} s, coverage $cov edges, $features features, corpus $(ls "$work" | wc -l) inputs, no crash"
done
