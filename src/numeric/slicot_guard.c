/*
 * Whether this build has SLICOT, for the functions that need it.
 */
#include "base/error.h"
#include "numeric/slicot.h"

int kiwi__slicot_required(const char *routine, const char *who,
                          kiwi_error *err) {
#ifdef KIWI_HAVE_SLICOT
  (void)routine;
  (void)who;
  (void)err;
  return KIWI_OK;
#else
  return kiwi__fail(err, KIWI_EUNAVAILABLE,
                    "%s: not available in this build (it needs SLICOT's %s; "
                    "libkiwidrive was built with -DKIWI_SLICOT=OFF)",
                    who, routine);
#endif
}
