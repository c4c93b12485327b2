/*
 * The version of the library that is linked (see kiwi/version.h).
 */
#include "kiwi/version.h"

const char *kiwi_version_string(void) { return KIWI_VERSION_STRING; }

int kiwi_version_number(void) { return KIWI_VERSION_NUMBER; }
