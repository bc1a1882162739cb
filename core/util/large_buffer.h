#pragma once
// Buffers of hundreds of megabytes (a chunk of checkpoint records) asked of the kernel in
// transparent huge pages where it allows them (Debian's default: for memory that asks, by
// madvise). A level-2 sample chunk of 0.34 GB is some 83 000 page faults in 4 KB pages and
// 170 in 2 MB pages; with the advice the level-2 bunny's lobe sample, two fresh chunks,
// went from 4.8 to 3.8 s (the same build with and without it).
#include <cstddef>
#include <vector>

namespace brt {

// `bytes` zero bytes; huge pages are advice, and a kernel without them gives small ones.
std::vector<char> large_buffer(std::size_t bytes);

}  // namespace brt
