/*
 * kiwi sweep's rows and progress line, the same from one process and from
 * MPI rank 0: one format, so that the file does not depend on which ran.
 */
#include <math.h>
#include <stdio.h>

#include "cli.h"

void cli_sweep_format(FILE *out, uint64_t sample, int status,
                      const double *values, size_t count) {
  fprintf(out, "%llu,%s", (unsigned long long)sample,
          status == KIWI_OK ? "ok" : kiwi_status_name(status));
  for (size_t k = 0; k < count; ++k) {
    if (isnan(values[k])) {
      fputc(',', out);
    } else {
      fprintf(out, ",%.17g", values[k]);
    }
  }
  fputc('\n', out);
}

void cli_sweep_progress(uint64_t done, uint64_t first, uint64_t total,
                        double started) {
  double rate = (double)(done - first) / (cli_now() - started);
  fprintf(stderr, "\rkiwi sweep: %llu of %llu samples, %.0f/s, %.0f s left ",
          (unsigned long long)done, (unsigned long long)total, rate,
          (double)(total - done) / rate);
}
