#include "core/util/program.h"

#include <fmt/format.h>

#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>

#include "core/util/error.h"
#include "core/util/parallel.h"

namespace brt {
namespace {

void inject_test_fault() {
  const char* fault = std::getenv("BRT_TEST_FAULT");
  if (!fault) return;
  const std::string f = fault;
  if (f == "error") throw Error("BRT_TEST_FAULT: an input error");
  if (f == "exception") throw std::runtime_error("BRT_TEST_FAULT: an internal error");
  if (f == "bad_alloc") throw std::bad_alloc();
  if (f == "worker") {
    WorkerErrors errors;
#pragma omp parallel for
    for (int i = 0; i < 64; ++i)
      errors.run(std::size_t(i), [i] {
        if (i == 37) throw std::runtime_error("BRT_TEST_FAULT: a failure in worker iteration 37");
      });
    errors.rethrow();
  }
}

}  // namespace

int run_program(const char* program, const std::function<int()>& work) {
  try {
    inject_test_fault();
    return work();
  } catch (const Error& e) {
    fmt::print(stderr, "{}: error: {}\n", program, e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "{}: error: out of memory (an allocation failed: give a lower --memory-limit to have such work refused "
               "up front, or free memory)\n",
               program);
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: internal error: {}\n", program, e.what());
    return 2;
  }
}

}  // namespace brt
