/*
 * The tests of what needs SLICOT (zeros, transfer functions, Riccati
 * designs, placement, norms, margins, subspace identification): skipped,
 * with a note, in a build without it (-DKIWI_SLICOT=OFF), where
 * test_no_slicot checks that those functions refuse with
 * KIWI_EUNAVAILABLE instead. Include after <cmocka.h>.
 */
#ifndef KIWI_TEST_NEEDS_SLICOT_H
#define KIWI_TEST_NEEDS_SLICOT_H

#include <stdio.h>

#include "kiwi/version.h"

#define KIWI_TEST_NEEDS_SLICOT()                                               \
  do {                                                                         \
    if (!kiwi_build_has(KIWI_FEATURE_SLICOT)) {                                \
      print_message("skipped: needs SLICOT (built with -DKIWI_SLICOT=OFF)\n"); \
      skip();                                                                  \
    }                                                                          \
  } while (0)

#endif /* KIWI_TEST_NEEDS_SLICOT_H */
