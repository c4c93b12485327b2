/*
 * kiwi crossval's output (cmd_crossval.c): each fold's fit and its
 * held-out runs, then the pooled table per group and speed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_crossval.h"

void kiwi_cli_cv_print_fold(const kiwi_cli_options *options,
                            const kiwi_cli_runs *runs,
                            const kiwi_cli_cv_run *cv, size_t fold,
                            size_t train, const char *const *names, size_t n,
                            const kiwi_fit_report *report) {
  int json = options->format == KIWI_FORMAT_JSON;
  size_t test = 0;
  for (size_t r = 0; r < runs->count; ++r) {
    test += cv[r].fold == fold;
  }
  if (json) {
    printf("%s\n    {\"fold\": %zu, \"train\": %zu, \"test\": %zu, "
           "\"params\": {",
           fold ? "," : "", fold + 1, train, test);
    for (size_t k = 0; k < n; ++k) {
      fputs(k ? ", " : "", stdout);
      kiwi_cli_json_string(stdout, names[k]);
      fputs(": ", stdout);
      kiwi_cli_json_number(stdout, report->value[k]);
    }
    fputs("},\n     \"runs\": [", stdout);
  } else {
    printf("Fold %zu: fitted on %zu runs (cost %.6g), %zu held out:", fold + 1,
           train, report->cost, test);
    for (size_t k = 0; k < n; ++k) {
      printf(" %s = %.6g", names[k], report->value[k]);
    }
    fputc('\n', stdout);
  }
  size_t shown = 0;
  for (size_t r = 0; r < runs->count; ++r) {
    const kiwi_cli_cv_run *c = &cv[r];
    if (c->fold != fold) {
      continue;
    }
    if (json) {
      fputs(shown++ ? ",\n       {\"file\": " : "\n       {\"file\": ", stdout);
      kiwi_cli_json_string(stdout, runs->files[r]);
      fputs(", \"group\": ", stdout);
      kiwi_cli_json_string(stdout, c->group);
      const char *keys[6] = {
          "speed",          "direction_deg",          "speed_pooled",
          "current_pooled", "black_box_speed_pooled", NULL};
      const double values[5] = {c->speed, c->direction, c->error[0],
                                c->error[1], c->error[2]};
      for (int k = 0; keys[k] != NULL; ++k) {
        printf(", \"%s\": ", keys[k]);
        kiwi_cli_json_number(stdout, values[k]);
      }
      fputc('}', stdout);
    } else {
      const char *file = strrchr(runs->files[r], '/');
      printf("  %-24s %-6s %.2f m/s %5.1f deg: speeds %5.2f %%, currents "
             "%5.1f %%",
             file != NULL ? file + 1 : runs->files[r], c->group, c->speed,
             c->direction, 100.0 * c->error[0], 100.0 * c->error[1]);
      if (!isnan(c->error[2])) {
        printf(", black box %5.2f %%", 100.0 * c->error[2]);
      }
      fputc('\n', stdout);
    }
  }
  fputs(json ? "]}" : "", stdout);
}

static int kiwi_cli_cv_compare(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The median of count values (sorted in place); NAN for none. */
static double kiwi_cli_cv_median(double *v, size_t count) {
  if (count == 0) {
    return (double)NAN;
  }
  qsort(v, count, sizeof *v, kiwi_cli_cv_compare);
  return count % 2 ? v[count / 2] : 0.5 * (v[count / 2 - 1] + v[count / 2]);
}

/* The pooled row of the runs in (group, speed). */
static void kiwi_cli_cv_row(const kiwi_cli_options *options,
                            const kiwi_cli_cv_run *cv, size_t count,
                            const char *group, double speed, int first,
                            double *scratch) {
  double *grey = scratch, *current = grey + count, *black = current + count;
  size_t runs = 0, better = 0;
  double worst = 0.0;
  for (size_t r = 0; r < count; ++r) {
    if (strcmp(cv[r].group, group) != 0 || cv[r].speed != speed) {
      continue;
    }
    grey[runs] = cv[r].error[0];
    current[runs] = cv[r].error[1];
    black[runs] = cv[r].error[2];
    better += cv[r].error[0] < cv[r].error[2];
    worst = fmax(worst, cv[r].error[0]);
    ++runs;
  }
  int boxed = runs > 0 && !isnan(black[0]);
  double values[5] = {kiwi_cli_cv_median(grey, runs), worst,
                      kiwi_cli_cv_median(current, runs),
                      boxed ? kiwi_cli_cv_median(black, runs) : (double)NAN,
                      boxed ? (double)better / (double)runs : (double)NAN};
  if (options->format == KIWI_FORMAT_JSON) {
    fputs(first ? "\n    {\"group\": " : ",\n    {\"group\": ", stdout);
    kiwi_cli_json_string(stdout, group);
    printf(", \"speed\": %.17g, \"runs\": %zu", speed, runs);
    static const char *const keys[5] = {
        "speed_median", "speed_max", "current_median", "black_box_speed_median",
        "better_than_black_box"};
    for (int k = 0; k < 5; ++k) {
      printf(", \"%s\": ", keys[k]);
      kiwi_cli_json_number(stdout, values[k]);
    }
    fputc('}', stdout);
    return;
  }
  printf("  %-8s %4.2f %4zu   %6.2f %%  %6.2f %%  %6.1f %%", group, speed, runs,
         100.0 * values[0], 100.0 * values[1], 100.0 * values[2]);
  if (boxed) {
    printf("   %6.2f %%   %5.1f %%", 100.0 * values[3], 100.0 * values[4]);
  }
  fputc('\n', stdout);
}

void kiwi_cli_cv_print_pooled(const kiwi_cli_options *options,
                              const kiwi_cli_cv_run *cv, size_t count) {
  int json = options->format == KIWI_FORMAT_JSON;
  fputs(json ? "\n  ],\n  \"pooled\": ["
             : "\nPooled over the folds (runs never fitted on): speed error "
               "beyond quantisation\n  group    m/s  runs   median    "
               "largest   current     black box  grey better\n",
        stdout);
  double *scratch = malloc((3 * count + 1) * sizeof *scratch);
  int first = 1;
  for (size_t r = 0; scratch != NULL && r < count; ++r) {
    int seen = 0; /* each (group, speed) once, in the runs' order */
    for (size_t s = 0; !seen && s < r; ++s) {
      seen =
          strcmp(cv[s].group, cv[r].group) == 0 && cv[s].speed == cv[r].speed;
    }
    if (!seen) {
      kiwi_cli_cv_row(options, cv, count, cv[r].group, cv[r].speed, first,
                      scratch);
      first = 0;
    }
  }
  free(scratch);
  fputs(json ? "\n  ]\n}\n" : "", stdout);
}
