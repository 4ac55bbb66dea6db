#include "lavender/common/text.h"

#include <gtest/gtest.h>

namespace lavender {
namespace {

TEST(CountOf, OneIsSingularEveryOtherCountPlural) {
  EXPECT_EQ(count_of(1, "run"), "1 run");
  EXPECT_EQ(count_of(0, "run"), "0 runs");
  EXPECT_EQ(count_of(2, "turn"), "2 turns");
  EXPECT_EQ(count_of(-1, "frame"), "-1 frames");
}

}  // namespace
}  // namespace lavender
