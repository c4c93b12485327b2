/**
 * @file
 * libkiwidrive: what the BLAS and LAPACK the process loaded allow. The
 * library's functions are reentrant, but each call runs BLAS and LAPACK
 * code, and a BLAS built single-threaded without locks (OpenBLAS's
 * SINGLE_THREADED builds, among them Debian's libopenblas0-serial) gives
 * wrong answers when two threads call it at once. The reference BLAS and
 * LAPACK, and OpenBLAS built for threads (libopenblas0-pthread,
 * libopenblas0-openmp), are safe.
 */
#ifndef KIWI_BLAS_H
#define KIWI_BLAS_H

#include "kiwi/export.h"

KIWI_BEGIN_DECLS

/** 1 when the loaded BLAS may be called from several threads at once; 0
 * for a single-threaded OpenBLAS (asked through openblas_get_parallel).
 * kiwi_sweep_run computes on one thread when it is 0.
 * @return 1 if the loaded BLAS may be called from several threads at once, else
 * 0
 */
KIWI_EXPORT int kiwi_blas_thread_safe(void);

/** The loaded BLAS in words: OpenBLAS's own configuration string, or
 * "a BLAS that is not OpenBLAS" (static storage).
 * @return the loaded BLAS's name (static string)
 */
KIWI_EXPORT const char *kiwi_blas_name(void);

KIWI_END_DECLS

#endif /* KIWI_BLAS_H */
