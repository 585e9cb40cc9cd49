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
fuzz_one() {  # target: a crash, a sanitizer report or a trap fails it, and its log is printed
  local target=$1 work=build-fuzz/corpus/$1 log=build-fuzz/$1.log
  rm -rf "$work" && mkdir -p "$work" && cp tests/fuzz/corpus/$target/* "$work/"
  if ! build-fuzz/bin/$target "$work" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/$target- > "$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz: $target FAILED (log: $log)"
    return 1
  fi
  local runs cov features
  runs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  cov=$(awk '/DONE/ {for (i = 1; i < NF; ++i) if ($i == "cov:") print $(i + 1)}' "$log")
  features=$(awk '/DONE/ {for (i = 1; i < NF; ++i) if ($i == "ft:") print $(i + 1)}' "$log")
  echo "fuzz: $target: $runs executions in ${seconds} s, coverage $cov edges, $features features, corpus $(ls "$work" | wc -l) inputs, no crash"
}
# One fuzzer per core at a time (each is single-threaded): the same time per target, half the wall time.
targets=(fuzz_sweep_config fuzz_csv fuzz_coefficients fuzz_runtime)
pids=()
for target in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do sleep 0.2; done
  fuzz_one "$target" > "build-fuzz/$target.result" 2>&1 &
  pids+=("$!")
done
failed=0
for i in "${!targets[@]}"; do
  wait "${pids[$i]}" || failed=1
  cat "build-fuzz/${targets[$i]}.result"
done
exit $failed
