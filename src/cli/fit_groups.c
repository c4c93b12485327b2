/*
 * The values of a fit that belong to one group of runs (a free name
 * "NAME@GROUP", kiwi/fit.h), for kiwi fit and kiwi crossval: a group's
 * parameters, and the fitted files, one per group when there are groups.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* Free name k's parameter name (its "@GROUP" cut) into base; its group
 * (NULL: every run's) returned. */
static const char *cli_free_split(const char *name, char *base, size_t cap) {
  const char *at = strchr(name, '@');
  size_t length = at != NULL ? (size_t)(at - name) : strlen(name);
  (void)snprintf(base, cap, "%.*s", (int)length, name);
  return at != NULL ? at + 1 : NULL;
}

int cli_free_list(const char *list, const char **names, size_t *count,
                  char **copy, kiwi_error *err) {
  *copy = malloc(strlen(list) + 1);
  if (*copy == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  strcpy(*copy, list);
  *count = 0;
  for (char *at = *copy; at != NULL;) {
    char *comma = strchr(at, ',');
    if (comma != NULL) {
      *comma = '\0';
    }
    if (*count == KIWI_FIT_MAX_FREE || at[0] == '\0') {
      return cli_error(err, KIWI_EARG,
                       "--free: 1 to %u non-empty names, comma-separated",
                       KIWI_FIT_MAX_FREE);
    }
    names[(*count)++] = at;
    at = comma != NULL ? comma + 1 : NULL;
  }
  return KIWI_OK;
}

int cli_fit_has_groups(const char *const *names, size_t n) {
  for (size_t k = 0; k < n; ++k) {
    if (strchr(names[k], '@') != NULL) {
      return 1;
    }
  }
  return 0;
}

int cli_fitted_for(const kiwi_params *fitted, const kiwi_fit_report *report,
                   const char *const *names, size_t n, const char *group,
                   kiwi_params **out, kiwi_error *err) {
  int status = kiwi_params_copy(out, fitted, err);
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    char base[64];
    const char *own = cli_free_split(names[k], base, sizeof base);
    if (own == NULL || group == NULL || strcmp(own, group) != 0) {
      continue; /* the shared values are in fitted already */
    }
    size_t length = strlen(base);
    if (length > 2 && strcmp(base + length - 2, "_*") == 0) {
      for (char c = '1'; status == KIWI_OK && c <= '3'; ++c) {
        base[length - 1] = c;
        status = kiwi_params_set(*out, base, report->value[k], err);
      }
    } else {
      status = kiwi_params_set(*out, base, report->value[k], err);
    }
  }
  if (status != KIWI_OK) {
    kiwi_params_free(*out);
    *out = NULL;
  }
  return status;
}

/* The parameter file of `params` at path, each value of a free name that
 * applies to `group` noted with its standard error. */
static int cli_write_one(const cli_options *options, const char *path,
                         const kiwi_params *params,
                         const kiwi_fit_report *report,
                         const char *const *names, size_t n, const char *group,
                         kiwi_error *err) {
  size_t total = kiwi_params_name_count();
  char(*notes_text)[160] = malloc(total * sizeof *notes_text);
  const char **notes = calloc(total, sizeof *notes);
  if (notes_text == NULL || notes == NULL) {
    free(notes_text);
    free(notes);
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < total; ++i) {
    const char *name = kiwi_params_name(i);
    for (size_t k = 0; k < n; ++k) {
      char base[64];
      const char *own = cli_free_split(names[k], base, sizeof base);
      if (own != NULL && (group == NULL || strcmp(own, group) != 0)) {
        continue;
      }
      size_t length = strlen(base);
      int tied = length > 2 && strcmp(base + length - 2, "_*") == 0;
      int match =
          tied ? strncmp(name, base, length - 1) == 0 && strlen(name) == length
               : strcmp(name, base) == 0;
      if (match) {
        (void)snprintf(notes_text[i], sizeof notes_text[i],
                       "fitted by kiwi fit: %.6g +- %.2g (standard error)%s",
                       report->value[k], report->stderr_[k],
                       report->identifiable[k] ? "" : ", not identifiable");
        notes[i] = notes_text[i];
      }
    }
  }
  FILE *out = fopen(path, "w");
  int status = KIWI_OK;
  if (out == NULL) {
    status = cli_error(err, CLI_EWRITE, "--out %s: cannot write it", path);
  } else {
    cli_params_write(out, params, KIWI_FORMAT_CSV, cli_source(options), notes);
    int bad = ferror(out);
    bad |= fclose(out) != 0;
    if (bad) {
      status = cli_error(err, CLI_EWRITE, "--out %s: write failed", path);
    }
  }
  free(notes_text);
  free(notes);
  return status;
}

int cli_write_fitted(const cli_options *options, const kiwi_params *fitted,
                     const kiwi_fit_report *report, const char *const *names,
                     size_t n, kiwi_error *err) {
  const char *path = options->out_path;
  const char *slot = strstr(path, "{group}");
  if (!cli_fit_has_groups(names, n)) {
    return cli_write_one(options, path, fitted, report, names, n, NULL, err);
  }
  if (slot == NULL) {
    return cli_error(err, KIWI_EARG,
                     "--out %s: the fit has values of groups (NAME@GROUP): "
                     "put {group} in the file name, for one file per "
                     "group",
                     path);
  }
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    char base[64];
    const char *group = cli_free_split(names[k], base, sizeof base);
    int seen = group == NULL;
    for (size_t j = 0; !seen && j < k; ++j) { /* each group once */
      const char *other = strchr(names[j], '@');
      seen = other != NULL && strcmp(other + 1, group) == 0;
    }
    if (seen) {
      continue;
    }
    char file[4096];
    (void)snprintf(file, sizeof file, "%.*s%s%s", (int)(slot - path), path,
                   group, slot + strlen("{group}"));
    kiwi_params *own = NULL;
    status = cli_fitted_for(fitted, report, names, n, group, &own, err);
    if (status == KIWI_OK) {
      status = cli_write_one(options, file, own, report, names, n, group, err);
    }
    kiwi_params_free(own);
  }
  return status;
}
