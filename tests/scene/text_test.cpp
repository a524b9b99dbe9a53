// The one human-readable number formatter (scene/text.h): the shortest text that reads back as
// the same double, and "0" for both zeros.
#include "scene/text.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

namespace phong {
namespace {

TEST(FormatNumber, IsTheShortestTextThatReadsBack) {
  EXPECT_EQ(format_number(0.1), "0.1");  // not 0.10000000000000001: 0.1 already reads back
  EXPECT_EQ(format_number(2), "2");
  EXPECT_EQ(format_number(-2.5), "-2.5");
  EXPECT_EQ(format_number(1e300), "1e+300");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.3333333333333333");  // 16 digits are needed
  for (const double x : {0.1, 1.0 / 3.0, 1e-320, std::numeric_limits<double>::max(), -123.456e-7})
    EXPECT_EQ(std::strtod(format_number(x).c_str(), nullptr), x) << format_number(x);
}

TEST(FormatNumber, NegativeZeroIsZero) {
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(0.0), "0");
}

TEST(FormatVec, ListsTheThreeNumbers) {
  EXPECT_EQ(format_vec(Vec3(1, -0.0, 0.5)), "[1, 0, 0.5]");
}

}  // namespace
}  // namespace phong
