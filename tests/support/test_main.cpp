// main() of every test program: progress lines would only clutter the test logs.
#include <gtest/gtest.h>

#include "core/util/progress.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  brt::Progress::set_enabled(false);
  return RUN_ALL_TESTS();
}
