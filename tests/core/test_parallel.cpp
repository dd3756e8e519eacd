// The core's parallel loops (src/core/parallel.h): every index runs once, and an exception thrown
// by the body leaves the OpenMP region as an ordinary exception (std::terminate otherwise).
#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/parallel.h"

namespace plane_ground::detail {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceOnAnyThreadCount) {
  for (const int threads : {1, 2, 3}) {
    std::vector<std::atomic<int>> runs(1000);
    parallel_for(1000, threads, [&](std::int64_t i) { ++runs[static_cast<std::size_t>(i)]; });
    parallel_for_dynamic(1000, threads,
                         [&](std::int64_t i) { ++runs[static_cast<std::size_t>(i)]; });
    for (const auto& r : runs) ASSERT_EQ(r.load(), 2) << threads << " threads";
  }
}

// Body that fails at one index; the others still run, and the call throws the failure.
template <typename Loop>
void expect_failure_carried_out(Loop&& loop, int threads) {
  std::atomic<int> done{0};
  try {
    loop(100, threads, [&](std::int64_t i) {
      if (i == 37) throw std::runtime_error("failed at " + std::to_string(i));
      ++done;
    });
    FAIL() << "no exception, " << threads << " threads";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "failed at 37");
  }
  // A serial loop stops at the failure; a parallel one finishes the other indices.
  if (threads > 1) {
    EXPECT_EQ(done.load(), 99);
  } else {
    EXPECT_EQ(done.load(), 37);
  }
}

TEST(ParallelFor, CarriesAnExceptionOutOfTheRegion) {
  for (const int threads : {1, 2, 3}) {
    expect_failure_carried_out([](std::int64_t n, int t, auto&& body) { parallel_for(n, t, body); },
                               threads);
    expect_failure_carried_out(
        [](std::int64_t n, int t, auto&& body) { parallel_for_dynamic(n, t, body); }, threads);
  }
}

TEST(ParallelFor, KeepsTheFirstOfSeveralExceptions) {
  // Every index fails: one exception comes out, whichever thread threw first.
  EXPECT_THROW(parallel_for(64, 2, [](std::int64_t) { throw std::logic_error("each"); }),
               std::logic_error);
}

}  // namespace
}  // namespace plane_ground::detail
