#!/usr/bin/env bash
# Sanitizer builds (issue 7): the whole ctest suite under AddressSanitizer + UndefinedBehavior-
# Sanitizer (GCC, -fno-sanitize-recover=all: the first finding fails the test), then the OpenMP
# paths under ThreadSanitizer.
#
# Why TSan uses clang and its libomp: GCC's libgomp is not built with TSan, so TSan cannot see its
# barriers and reports every hand-over between OpenMP threads as a race (false positives that no
# suppression of libgomp frames removes, since the reported accesses are in our code). LLVM's
# libomp (Debian: libomp-14-dev) with its Archer tool (libarcher.so, loaded through
# OMP_TOOL_LIBRARIES) tells TSan about every OpenMP synchronisation, so what TSan reports is real.
# PCL's own libraries stay uninstrumented (ignore_noninstrumented_modules=1).
#
# Usage: scripts/sanitize.sh [asan|tsan|all]   (default all)
# Environment: JOBS (default nproc), ASAN_BUILD_DIR (build-asan), TSAN_BUILD_DIR (build-tsan).
# On 2 cores: about 20 minutes for ASan (build + suite), 5 for TSan.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
asan_dir=${ASAN_BUILD_DIR:-build-asan}
tsan_dir=${TSAN_BUILD_DIR:-build-tsan}

if [ "$what" = asan ] || [ "$what" = all ]; then
  # Benchmarks are not tests; RelWithDebInfo keeps the suite fast enough and the stacks readable.
  cmake -S . -B "$asan_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DPLANE_GROUND_SANITIZE=address,undefined -DPLANE_GROUND_BUILD_BENCHMARKS=OFF
  cmake --build "$asan_dir" -j "$jobs"
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    ctest --test-dir "$asan_dir" --output-on-failure -j "$jobs" --timeout 1500
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  archer=/usr/lib/llvm-14/lib/libarcher.so
  if ! command -v clang++ >/dev/null || [ ! -f "$archer" ]; then
    echo "sanitize.sh: TSan needs clang++ and libomp-14-dev (LLVM's OpenMP with Archer): " \
         "apt-get install clang libomp-14-dev" >&2
    exit 1
  fi
  cmake -S . -B "$tsan_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPLANE_GROUND_SANITIZE=thread \
    -DPLANE_GROUND_BUILD_TOOLS=OFF -DPLANE_GROUND_BUILD_EXAMPLES=OFF -DPLANE_GROUND_BUILD_BENCHMARKS=OFF
  # The suites that run the OpenMP paths (num_threads > 1) and the std::thread test.
  tsan_tests=(test_concurrency test_ground_segmenter test_plane_fit_ground_filter
              test_gpf_ground_filter test_ransac_ground_filter)
  # Set before building: gtest_discover_tests runs the executables at build time. The
  # suppressions cover third-party libraries only (tests/tsan.supp says which and why).
  export OMP_TOOL_LIBRARIES=$archer
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1:suppressions=$(pwd)/tests/tsan.supp}
  cmake --build "$tsan_dir" -j "$jobs" --target "${tsan_tests[@]}"
  # Run directly (ctest knows the GoogleTest cases, not the executables); real-scan cases read
  # PLANE_GROUND_DATA_DIR as under ctest and skip without it.
  export PLANE_GROUND_DATA_DIR=${PLANE_GROUND_DATA_DIR:-$(pwd)/../shared/data}
  for t in "${tsan_tests[@]}"; do
    echo "== TSan: $t"
    "$tsan_dir/bin/$t" --gtest_brief=1
  done
fi
