/*
 * The loaded BLAS (kiwi/blas.h), asked at run time: OpenBLAS exports
 * openblas_get_parallel (0: built single-threaded, whose buffers are not
 * guarded against concurrent calls) and openblas_get_config; any other
 * BLAS exports neither. Looked up in the process's global scope, where the
 * libblas.so.3 the library links against is.
 */
#define _GNU_SOURCE

#include <dlfcn.h>
#include <stddef.h>

#include "kiwi/blas.h"

typedef int (*kiwi__openblas_parallel_fn)(void);
typedef char *(*kiwi__openblas_config_fn)(void);

int kiwi_blas_thread_safe(void) {
  void *symbol = dlsym(RTLD_DEFAULT, "openblas_get_parallel");
  if (symbol == NULL) {
    return 1;
  }
  kiwi__openblas_parallel_fn parallel;
  *(void **)&parallel = symbol; /* POSIX: a function from dlsym */
  return parallel() != 0;
}

const char *kiwi_blas_name(void) {
  void *symbol = dlsym(RTLD_DEFAULT, "openblas_get_config");
  if (symbol == NULL) {
    return "a BLAS that is not OpenBLAS";
  }
  kiwi__openblas_config_fn config;
  *(void **)&config = symbol;
  return config();
}
