#pragma once
// Parallel loops: when one is worth running, and how a failure inside one reaches the caller.
//
// Waking OpenMP's threads costs microseconds, and with its default (active) wait policy the
// workers then spin for a while after every region, competing with the main thread:
// thousands of tiny regions made a 4 x 3 x 3 CTA fit take 1.4 s instead of milliseconds.
// Loops below this much work (roughly multiply-adds or element visits) run on the calling
// thread: `#pragma omp parallel for if (worth_parallel(n))`.
//
// An exception leaving an OpenMP loop's body ends the program (std::terminate: "internal
// error" at best, an abort with a core dump at worst), so a body that can throw (a file
// read, an allocation, a brt::Error) runs through WorkerErrors:
//   WorkerErrors errors;
//   #pragma omp parallel for
//   for (std::size_t i = 0; i < n; ++i) errors.run(i, [&] { ... });
//   errors.rethrow();
#include <atomic>
#include <cstddef>
#include <exception>
#include <limits>
#include <mutex>

namespace brt {

constexpr std::size_t kParallelWork = 1 << 15;

constexpr bool worth_parallel(std::size_t work) { return work >= kParallelWork; }

// Keeps the exception of the lowest failed iteration and rethrows it on the calling thread.
// Iterations above a failed one are skipped; those below it still run, so the error
// reported is the same at any thread count.
class WorkerErrors {
 public:
  template <typename Body>
  void run(std::size_t iteration, Body&& body) noexcept {
    if (iteration > lowest_failed_.load(std::memory_order_relaxed)) return;
    try {
      body();
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (iteration < lowest_failed_.load(std::memory_order_relaxed)) {
        lowest_failed_.store(iteration, std::memory_order_relaxed);
        error_ = std::current_exception();
      }
    }
  }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::atomic<std::size_t> lowest_failed_{std::numeric_limits<std::size_t>::max()};
  std::mutex mutex_;
  std::exception_ptr error_;
};

}  // namespace brt
