#include <gtest/gtest.h>
#include "shadelab/frame.h"
TEST(Frame, ResizeAllocatesAllPlanes) {
  shadelab::Frame f;
  f.resize(4, 3);
  EXPECT_EQ(f.color.size(), 12u);
  EXPECT_EQ(f.depth.size(), 12u);
  EXPECT_EQ(f.coverage.size(), 12u);
  EXPECT_EQ(f.index(1, 2), 9u);
}
