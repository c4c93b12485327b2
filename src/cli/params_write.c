/*
 * A parameter set written as a parameter file, shared by kiwi params and
 * fit --out (cli.h).
 */
#include <stdio.h>

#include "cli.h"

void cli_params_write(FILE *out, const kiwi_params *params, cli_format format,
                      const char *source, const char *const *notes) {
  size_t count = kiwi_params_name_count();
  if (format == KIWI_FORMAT_JSON) {
    fputs("{\n", out);
  } else if (format == KIWI_FORMAT_CSV) {
    fprintf(out, "name,value,unit,description\n# %s, in SI units\n", source);
  } else {
    fprintf(out, "Parameters of %s (SI units):\n", source);
  }
  double wheels = 0.0; /* a layout's wheels: no "[optional]" marks */
  (void)kiwi_params_get(params, "wheels", &wheels, NULL);
  size_t last = 0; /* the last one printed, for the JSON commas */
  for (size_t i = 0; i < count; ++i) {
    last = kiwi_params_applies(params, i) ? i : last;
  }
  for (size_t i = 0; i < count; ++i) {
    if (!kiwi_params_applies(params, i)) {
      continue;
    }
    const char *name = kiwi_params_name(i);
    double value = 0.0;
    (void)kiwi_params_get(params, name, &value, NULL);
    switch (format) {
    case KIWI_FORMAT_JSON:
      fprintf(out, "  \"%s\": {\"value\": %.17g, \"unit\": ", name, value);
      cli_json_string(out, kiwi_params_unit(i));
      fprintf(out, "}%s\n", i < last ? "," : "");
      break;
    case KIWI_FORMAT_CSV:
      fprintf(out, "%s,%.17g,%s,%s%s%s\n", name, value, kiwi_params_unit(i),
              kiwi_params_description(i),
              notes != NULL && notes[i] != NULL ? "; " : "",
              notes != NULL && notes[i] != NULL ? notes[i] : "");
      break;
    case KIWI_FORMAT_TEXT:
      fprintf(out, "  %-8s %22.15g %-10s %s%s\n", name, value,
              kiwi_params_unit(i), kiwi_params_description(i),
              kiwi_params_required(i) || wheels > 0.0 ? "" : " [optional]");
      break;
    }
  }
  if (format == KIWI_FORMAT_JSON) {
    fputs("}\n", out);
  }
}
