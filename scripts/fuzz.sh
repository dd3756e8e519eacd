#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz) with clang, ASan and UBSan, and runs each for a
# bounded time from its seed corpus (tests/fuzz/corpus/<fuzzer>). New inputs go to the build
# folder, never into the repository; a crash, leak, timeout or out-of-memory fails the script
# and leaves the input in $FUZZ_BUILD_DIR/artifacts/ (turn it into a regression test in
# tests/robustness/test_bad_input.cpp or tests/io/test_bad_files.cpp).
#
# Usage: scripts/fuzz.sh [SECONDS_TOTAL]   (default 60: 15 s per fuzzer)
# Environment: JOBS (default nproc), FUZZ_BUILD_DIR (build-fuzz), FUZZERS (names to run).
# Needs clang, libclang-rt-14-dev (libFuzzer) and libomp-14-dev (clang's OpenMP).
set -euo pipefail
cd "$(dirname "$0")/.."
total=${1:-60}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
dir=${FUZZ_BUILD_DIR:-build-fuzz}
read -r -a fuzzers <<<"${FUZZERS:-fuzz_kitti_bin fuzz_labels fuzz_pcd fuzz_core}"
per=$(( total / ${#fuzzers[@]} ))
[ "$per" -ge 1 ] || per=1

cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DPLANE_GROUND_SANITIZE=address,undefined -DPLANE_GROUND_BUILD_FUZZERS=ON \
  -DPLANE_GROUND_BUILD_TOOLS=OFF -DPLANE_GROUND_BUILD_EXAMPLES=OFF -DPLANE_GROUND_BUILD_BENCHMARKS=OFF
cmake --build "$dir" -j "$jobs" --target "${fuzzers[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$dir/artifacts"
failed=()
for f in "${fuzzers[@]}"; do
  work="$dir/corpus/$f"
  mkdir -p "$work"
  echo "== $f: ${per} s"
  # -rss_limit_mb: a reader that trusts a size field and allocates gigabytes is a finding too.
  # -seed: the same mutations on every run (FUZZ_SEED=0 asks libFuzzer for a random one), so a
  # CI run repeats what was checked before it; a longer local run with another seed explores more.
  if ! "$dir/bin/$f" -seed="${FUZZ_SEED:-1}" -max_total_time="$per" -rss_limit_mb=2048 -timeout=20 \
        -max_len=8192 -print_final_stats=1 -artifact_prefix="$dir/artifacts/$f-" \
        "$work" "tests/fuzz/corpus/$f"; then
    failed+=("$f")
  fi
done
if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]} (inputs in $dir/artifacts/)" >&2
  exit 1
fi
echo "fuzz.sh: ${#fuzzers[@]} fuzzers, ${per} s each, no findings"
