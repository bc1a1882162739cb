#pragma once
// Buffers of hundreds of megabytes (a chunk of checkpoint records) asked of the kernel in
// transparent huge pages where it allows them (Debian's default: for memory that asks, by
// madvise). A fresh gigabyte in 4 KB pages is some 260 000 page faults, about half a
// second on a virtual machine; in 2 MB pages, 512. The lobe sample of the level-2 bunny,
// two fresh gigabytes, went from 4.8 to 3.8 s.
#include <cstddef>
#include <vector>

namespace brt {

// `bytes` zero bytes; huge pages are advice, and a kernel without them gives small ones.
std::vector<char> large_buffer(std::size_t bytes);

}  // namespace brt
