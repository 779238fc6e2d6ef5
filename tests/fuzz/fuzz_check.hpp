#pragma once
// FUZZ_CHECK(cond, what): the oracle of a fuzz target. A false condition prints what was
// violated and aborts, which libFuzzer reports as a crash and saves the input as crash-<sha1>.
#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond, what)                                                                     \
  do {                                                                                             \
    if (!(cond)) {                                                                                 \
      std::fprintf(stderr, "fuzz oracle violated at %s:%d: %s (%s)\n", __FILE__, __LINE__, (what), \
                   #cond);                                                                         \
      std::abort();                                                                                \
    }                                                                                              \
  } while (false)
