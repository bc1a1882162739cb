// WorkerErrors: an exception inside an OpenMP loop reaches the caller (not std::terminate),
// and it is the same one at any thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <new>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "core/util/parallel.h"

namespace brt {
namespace {

// Iterations 300 and 700 fail; the lowest is reported and every iteration below it ran.
std::string failing_loop(int threads, std::vector<char>& ran) {
  omp_set_num_threads(threads);
  ran.assign(1000, 0);
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 7)
  for (std::size_t i = 0; i < ran.size(); ++i)
    errors.run(i, [&] {
      ran[i] = 1;
      if (i == 700) throw std::bad_alloc();
      if (i == 300) throw Error("iteration 300");
    });
  try {
    errors.rethrow();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "nothing thrown";
}

TEST(WorkerErrors, TheLowestFailedIterationsErrorReachesTheCallerAtAnyThreadCount) {
  const int threads = omp_get_max_threads();
  for (const int t : {1, 2, 3, 8}) {
    std::vector<char> ran;
    EXPECT_EQ(failing_loop(t, ran), "iteration 300") << t << " threads";
    for (std::size_t i = 0; i <= 300; ++i) ASSERT_TRUE(ran[i]) << "iteration " << i << " skipped at " << t;
  }
  omp_set_num_threads(threads);
  WorkerErrors none;
#pragma omp parallel for
  for (int i = 0; i < 100; ++i) none.run(std::size_t(i), [] {});
  EXPECT_NO_THROW(none.rethrow());
}

}  // namespace
}  // namespace brt
