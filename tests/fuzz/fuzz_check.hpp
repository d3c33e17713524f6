#pragma once
// FUZZ_CHECK(cond): an invariant of a fuzz target. Unlike assert() it stays active in every build type (the
// fuzz build and the replay tests of the release/asan presets), and it aborts, which libFuzzer reports as a
// finding.
#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond)                                                                     \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)
