/*
 * Private: a parallel loop for the library's own threads (kiwi_fit's runs,
 * kiwi_sweep_run's samples): jobs claimed one at a time from an atomic
 * counter, so that a slow job holds up no thread, and each job writes only
 * its own results, so that the numbers do not depend on the thread count.
 */
#ifndef KIWI_SRC_BASE_PARALLEL_H
#define KIWI_SRC_BASE_PARALLEL_H

#include <stddef.h>

/* Threads to use for `asked` (0: one per online core), at most `most`;
 * 1 when the BLAS loaded is not safe to call from several threads. */
size_t kiwi__thread_count(size_t asked, size_t most);

/* job(index, context) for every index < count, on `threads` threads (this
 * one among them). A thread that cannot be started leaves its share to the
 * others: every job runs whatever happens. */
void kiwi__parallel_for(size_t count, size_t threads,
                        void (*job)(size_t index, void *context),
                        void *context);

#endif /* KIWI_SRC_BASE_PARALLEL_H */
