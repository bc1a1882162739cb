// large_buffer: the size asked for, every byte zero, whether or not the sizes reach a
// whole huge page (the advice covers only whole 2 MB pages inside the buffer).
#include <gtest/gtest.h>

#include <algorithm>

#include "core/util/large_buffer.h"

namespace brt {
namespace {

TEST(LargeBuffer, HoldsTheBytesAskedForAllZeroAndWritable) {
  for (const std::size_t bytes : {std::size_t(0), std::size_t(1), (std::size_t(2) << 20) - 1, std::size_t(2) << 20,
                                  (std::size_t(5) << 20) + 3}) {
    std::vector<char> buffer = large_buffer(bytes);
    ASSERT_EQ(buffer.size(), bytes);
    EXPECT_TRUE(std::all_of(buffer.begin(), buffer.end(), [](char c) { return c == 0; })) << bytes << " bytes";
    for (std::size_t i = 0; i < bytes; i += 4093) buffer[i] = char(i % 127 + 1);
    for (std::size_t i = 0; i < bytes; i += 4093) ASSERT_EQ(buffer[i], char(i % 127 + 1));
  }
}

}  // namespace
}  // namespace brt
