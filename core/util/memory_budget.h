#pragma once
// How much memory a run may use, checked before large allocations: an input that asks for
// more than the machine has (a 20000^2 image from a small compressed file, six levels of
// subdivision, the largest resolution the loader accepts) is refused up front, naming the
// estimate, instead of ending in std::bad_alloc after minutes of work. The limit is the
// memory this machine has available when the run starts (MemAvailable in /proc/meminfo),
// or what a --memory-limit option sets; one per process, like the thread count.
#include <cstdint>
#include <string>

namespace brt {

// The bytes the machine can still give this process (0 when /proc/meminfo cannot tell).
std::uint64_t available_memory_bytes();

// `gb` > 0: the limit in GB; 0: the available memory (the default).
void set_memory_limit_gb(double gb);
double memory_limit_bytes();

// Throws brt::Error "WHAT needs about X GB of memory, above the limit of Y GB (...)" unless
// `bytes` fits in the limit.
void check_memory(double bytes, const std::string& what);

}  // namespace brt
