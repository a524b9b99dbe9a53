// What a test needs from the machine (a program, a file of a Debian package): without it the
// test is skipped, except under CI=true, where setup.sh has installed everything, so a missing
// piece is a failure, not a skip. The one definition every suite uses.
#pragma once

#include <cstdlib>
#include <string_view>

#include <gtest/gtest.h>

namespace phong::test {

inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string_view(ci) == "true";
}

}  // namespace phong::test

// In a test body: skips (or fails under CI=true) unless `available`; `what` names the missing
// piece and where it comes from.
#define PHONG_REQUIRE(available, what)                                                            \
  do {                                                                                            \
    if (!(available)) {                                                                           \
      if (::phong::test::in_ci()) GTEST_FAIL() << what << " is missing, and CI=true: a failure, not a skip"; \
      GTEST_SKIP() << what << " is missing (setup.sh installs it)";                               \
    }                                                                                             \
  } while (false)
