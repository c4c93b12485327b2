/*
 * The version of the library that is linked (see kiwi/version.h).
 */
#include "kiwi/version.h"

const char *kiwi_version_string(void) { return KIWI_VERSION_STRING; }

int kiwi_version_number(void) { return KIWI_VERSION_NUMBER; }

int kiwi_build_has(int feature) {
#ifdef KIWI_HAVE_SLICOT
  return feature == KIWI_FEATURE_SLICOT;
#else
  (void)feature;
  return 0;
#endif
}
