/*
 * The parallel loop (parallel.h) on POSIX threads.
 */
#define _POSIX_C_SOURCE 200809L

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

#include "base/parallel.h"
#include "kiwi/blas.h"

size_t kiwi__thread_count(size_t asked, size_t most) {
  if (!kiwi_blas_thread_safe()) {
    return 1; /* a single-threaded OpenBLAS: one call at a time */
  }
  size_t threads = asked;
  if (threads == 0) {
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    threads = cores > 0 ? (size_t)cores : 1;
  }
  return threads < most ? threads : most;
}

typedef struct kiwi__loop {
  atomic_size_t next;
  size_t count;
  void (*job)(size_t index, void *context);
  void *context;
} kiwi__loop;

static void *kiwi__loop_worker(void *arg) {
  kiwi__loop *loop = arg;
  for (;;) {
    size_t index = atomic_fetch_add(&loop->next, 1);
    if (index >= loop->count) {
      return NULL;
    }
    loop->job(index, loop->context);
  }
}

void kiwi__parallel_for(size_t count, size_t threads,
                        void (*job)(size_t index, void *context),
                        void *context) {
  kiwi__loop loop;
  atomic_init(&loop.next, 0);
  loop.count = count;
  loop.job = job;
  loop.context = context;
  size_t extra = threads > 1 ? threads - 1 : 0;
  extra = extra < count ? extra : (count > 0 ? count - 1 : 0);
  pthread_t *tid = extra > 0 ? malloc(extra * sizeof *tid) : NULL;
  size_t started = 0;
  while (tid != NULL && started < extra &&
         pthread_create(&tid[started], NULL, kiwi__loop_worker, &loop) == 0) {
    ++started;
  }
  (void)kiwi__loop_worker(&loop); /* this thread works too */
  for (size_t k = 0; k < started; ++k) {
    pthread_join(tid[k], NULL);
  }
  free(tid);
}
