// The one capped diagnostics list (scene/diagnostics.h) both loaders report through.
#include "scene/diagnostics.h"

#include <gtest/gtest.h>

#include <string>

namespace phong {
namespace {

TEST(CappedDiagnostics, ReportsAtMostTheCapThenOneStoppingLine) {
  CappedDiagnostics list("f.obj", 2);  // reports 2, keeps 3 (one more, to know there are more)
  EXPECT_TRUE(list.add({"f.obj:1", "a"}));
  EXPECT_TRUE(list.add({"f.obj:2", "b"}));
  EXPECT_FALSE(list.add({"f.obj:3", "c"}));  // the third fills it
  EXPECT_TRUE(list.full());
  EXPECT_FALSE(list.add({"f.obj:4", "d"}));  // refused
  EXPECT_EQ(format(list.finish()),
            "f.obj:1: error: a\nf.obj:2: error: b\nf.obj: error: too many errors; stopping\n");
}

TEST(CappedDiagnostics, AtTheCapThereIsNoStoppingLine) {
  CappedDiagnostics list("f.obj", 2);
  list.add({"f.obj:1", "a"});
  list.add({"f.obj:2", "b"});
  EXPECT_FALSE(list.full());
  EXPECT_EQ(format(list.finish()), "f.obj:1: error: a\nf.obj:2: error: b\n");
}

TEST(CappedDiagnostics, SortsByKeyAndKeepsTheOrderOfEqualKeys) {
  CappedDiagnostics list("s.json", 3, 10);
  list.add({"s.json#/b", "second"}, {3});
  list.add({"s.json#/a", "first"}, {1});
  list.add({"s.json#/b", "third"}, {3});
  list.add({"s.json#/c", "fourth"}, {5});
  // Sorted {1}, {3}, {3}, {5}; the cap of 3 then cuts the fourth.
  EXPECT_EQ(format(list.finish()),
            "s.json#/a: error: first\ns.json#/b: error: second\ns.json#/b: error: third\n"
            "s.json: error: too many errors; stopping\n");
}

}  // namespace
}  // namespace phong
