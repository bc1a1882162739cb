#pragma once
// When a loop is worth running in parallel. Waking OpenMP's threads costs microseconds, and
// with its default (active) wait policy the workers then spin for a while after every
// region, competing with the main thread: thousands of tiny regions made a 4 x 3 x 3 CTA
// fit take 1.4 s instead of milliseconds. Loops below this much work (roughly multiply-adds
// or element visits) run on the calling thread: `#pragma omp parallel for if (worth_parallel(n))`.
#include <cstddef>

namespace brt {

constexpr std::size_t kParallelWork = 1 << 15;

constexpr bool worth_parallel(std::size_t work) { return work >= kParallelWork; }

}  // namespace brt
