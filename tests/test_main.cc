// GoogleTest main for every sagat test. The library logs nothing: errors are exceptions or
// statuses (README, Design), and only the `sagat` command writes to stderr.
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
