#!/usr/bin/env bash
# libFuzzer over every reader of untrusted files (STL, scenario YAML/JSON, PNG/JPEG, sphere
# and particle CSV, checkpoints), each for SECONDS (default 30), starting from the seed
# corpus in tests/fuzz/corpus/. Built with clang in build-fuzz/ (-DPB_FUZZ=ON). A crash,
# a sanitizer report or an exception other than pb::Error stops it with the input saved as
# build-fuzz/crash-*; add such an input to the corpus and a regression test.
# `ci` instead of SECONDS: a fixed seed and a fixed number of runs per target (about 15 s
# each on 2 cores), without the comparison-operand dictionary (-use_cmp=0): that dictionary
# holds the run's stack addresses, so with it the same seed mutated differently on every
# machine and CI explored inputs no run here had seen.
# Usage: bash scripts/fuzz.sh [SECONDS | ci]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-30}
declare -A CI_RUNS=([mesh]=15000 [scenario]=2500 [image]=40000 [csv]=50000 [checkpoint]=30000)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DPB_FUZZ=ON -DPB_BUILD_TESTS=OFF > /dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_all
export ASAN_OPTIONS=detect_leaks=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for target in mesh scenario image csv checkpoint; do
  corpus="$work/$target"
  mkdir -p "$corpus"
  cp tests/fuzz/corpus/"$target"/* "$corpus"/ 2>/dev/null || true
  if [ "$target" = checkpoint ]; then PB_FUZZ_WRITE_SEED="$corpus/valid.bin" build-fuzz/tests/fuzz/fuzz_checkpoint; fi
  if [ "$target" = image ]; then PB_FUZZ_WRITE_SEED="$corpus" build-fuzz/tests/fuzz/fuzz_image; fi
  if [ "$SECONDS_EACH" = ci ]; then
    limit="-seed=1 -use_cmp=0 -runs=${CI_RUNS[$target]}"
    echo "fuzz: $target, ${CI_RUNS[$target]} runs from seed 1"
  else
    limit="-max_total_time=$SECONDS_EACH"
    echo "fuzz: $target for ${SECONDS_EACH} s"
  fi
  # shellcheck disable=SC2086
  if ! (cd build-fuzz && tests/fuzz/fuzz_"$target" $limit -rss_limit_mb=2048 \
        -malloc_limit_mb=1024 -timeout=10 "$corpus" > "$work/$target.log" 2>&1); then
    tail -40 "$work/$target.log"
    echo "fuzz: $target found a problem (the input is in build-fuzz/)"
    exit 1
  fi
  grep -E "^#[0-9]+" "$work/$target.log" | tail -1 || true
done
echo "fuzz: all targets clean"
