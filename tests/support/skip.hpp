#pragma once
// A test case that cannot run here (e.g. needs root) calls skip_test() and returns: doctest has no skip
// decided at run time, so the main (doctest_main.cpp) exits with kSkipExitCode when every test case it ran
// skipped, and bikesim_add_test tells ctest that code means "skipped" (SKIP_RETURN_CODE) instead of a silent
// pass.
#include <doctest/doctest.h>

namespace bikesim::test {

inline constexpr int kSkipExitCode = 77;

// Test cases that called skip_test() in this run.
int& skipped_test_cases();

// Says why in the test's output and counts the skip; the caller returns from the test case.
inline void skip_test(const char* why) {
  MESSAGE("skipped: " << why);
  ++skipped_test_cases();
}

}  // namespace bikesim::test
