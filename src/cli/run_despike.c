/*
 * kiwi fit, validate, crossval, ...: the measured speeds cleaned of their
 * single-row spikes (--despike K) before any comparison uses them.
 */
#include <stdlib.h>

#include "cli/cli.h"

int cli_despike_runs(cli_runs *runs, double k, kiwi_error *err) {
  kiwi_hampel_options options = KIWI_HAMPEL_OPTIONS_INIT;
  options.k = k;
  /* one encoder step is never a spike (a flat stretch has MAD 0) */
  options.min_deviation = runs->columns.speed_quantum;
  runs->despike = k;
  for (size_t r = 0; r < runs->count; ++r) {
    const char *names[KIWI_RUN_MAX_MOTORS];
    size_t count = 0, index = 0, replaced = 0;
    for (size_t j = 0; j < KIWI_RUN_MAX_MOTORS; ++j) {
      const char *name = cli_run_column(runs, 1, j);
      if (name != NULL &&
          kiwi_measurement_find(runs->data[r], name, &index, NULL) == KIWI_OK) {
        names[count++] = name;
      }
    }
    if (count == 0) {
      continue; /* no speeds: the library names what is missing */
    }
    kiwi_measurement *clean = NULL;
    int status = kiwi_measurement_hampel(&clean, runs->data[r], names, count,
                                         &options, &replaced, err);
    if (status != KIWI_OK) {
      return status;
    }
    kiwi_measurement_free(runs->data[r]);
    runs->data[r] = clean;
    runs->runs[r].data = clean;
    runs->spikes += replaced;
  }
  return KIWI_OK;
}
