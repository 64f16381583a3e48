// Tests of bugs found here in code this suite does not own (readers, spec parser, engines,
// command): each test states the correct behaviour and is skipped, naming the bug, until
// the bug is fixed. DVRDIFF_RUN_KNOWN_BUGS=1 runs them anyway, to check a fix:
//   DVRDIFF_RUN_KNOWN_BUGS=1 ctest -R 'FuzzRegressions|SplatsBeyondTheIntRange'
// docs/robustness.md lists them under "Known bugs".
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#define DVRDIFF_KNOWN_BUG(reason)                                          \
  do {                                                                     \
    const char* run_ = std::getenv("DVRDIFF_RUN_KNOWN_BUGS");              \
    if (!(run_ && std::strcmp(run_, "1") == 0)) GTEST_SKIP() << (reason);  \
  } while (0)
