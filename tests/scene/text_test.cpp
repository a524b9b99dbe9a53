// The one human-readable number formatter (scene/text.h): the shortest text that reads back as
// the same double, and "0" for both zeros; and the one "did you mean" rule (the loader's keys
// and values, the command line's commands).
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

TEST(PlainList, JoinsWithCommasAndTheLastJoin) {
  EXPECT_EQ(plain_list({"a", "b", "c"}), "a, b or c");
  EXPECT_EQ(plain_list({"a", "b"}, " and "), "a and b");
  EXPECT_EQ(plain_list({"a"}), "a");
  EXPECT_EQ(plain_list({}), "");
}

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("render", "render"), 0u);
  EXPECT_EQ(edit_distance("rendr", "render"), 1u);   // one insertion (e)
  EXPECT_EQ(edit_distance("rnederr", "render"), 2u);  // swap n/e, delete r
  EXPECT_EQ(edit_distance("rdius", "radius"), 1u);
  EXPECT_EQ(edit_distance("raidus", "radius"), 1u);  // adjacent transposition counts 1, not 2
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // k→s, e→i, +g
}

TEST(Closest, TheNearestWithinTwoEditsAndShorterThanTheWord) {
  const std::vector<std::string_view> commands{"render", "export-pov", "validate", "explain", "compare"};
  EXPECT_EQ(closest("rendr", commands), "render");
  EXPECT_EQ(closest("explian", commands), "explain");   // one swap
  EXPECT_EQ(closest("exlpain", commands), "explain");
  EXPECT_EQ(closest("frobnicate", commands), std::nullopt);  // ≥ 3 edits from every command
  EXPECT_EQ(closest("x", {"n"}), std::nullopt);  // distance 1 is not below the word's length 1
  EXPECT_EQ(closest("ab", {"ax", "ay"}), "ax");   // a tie goes to the earlier candidate
}

// The published FNV-1a 64-bit test vectors, and bytes above 0x7f (read as unsigned, whatever
// char's signedness): the export's include names and the images' identity depend on these bits.
TEST(Fnv1a64, IsTheStandardHash) {
  EXPECT_EQ(fnv1a_64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a_64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a_64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(fnv1a_64(std::string_view("\xff\x00\x80", 3)), 0xf920891be415651eull);
}

}  // namespace
}  // namespace phong
