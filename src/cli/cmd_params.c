/*
 * `kiwi params`: validate a parameter file and print it in SI units.
 */
#include <stdio.h>

#include "cli.h"

static const char cli_params_usage[] =
    "Usage: kiwi params [--params FILE] [--format text|json|csv]\n"
    "\n"
    "Validates the parameter file FILE (default: the built-in MOGI Ethon)\n"
    "and prints every parameter in SI units.\n"
    "\n"
    "  --params FILE   parameter file (CSV: name,value,unit,description)\n"
    "  --format F      text (default): an aligned table;\n"
    "                  json: {\"NAME\": {\"value\": V, \"unit\": U}, ...};\n"
    "                  csv: a parameter file in SI units, readable by "
    "--params\n"
    "\n"
    "Exit status: 0 success, 2 bad input or usage.\n";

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
  for (size_t i = 0; i < count; ++i) {
    const char *name = kiwi_params_name(i);
    double value = 0.0;
    (void)kiwi_params_get(params, name, &value, NULL);
    switch (format) {
    case KIWI_FORMAT_JSON:
      fprintf(out, "  \"%s\": {\"value\": %.17g, \"unit\": ", name, value);
      cli_json_string(out, kiwi_params_unit(i));
      fprintf(out, "}%s\n", i + 1 < count ? "," : "");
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
              kiwi_params_required(i) ? "" : " [optional]");
      break;
    }
  }
  if (format == KIWI_FORMAT_JSON) {
    fputs("}\n", out);
  }
}

static int cli_params_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *params = NULL;
  int status = cli_load_params(options, &params, &err);
  if (status != KIWI_OK) {
    return cli_fail(&err, status);
  }
  cli_params_write(stdout, params, options->format, cli_source(options), NULL);
  kiwi_params_free(params);
  return cli_finish();
}

const cli_command cli_params = {
    "params",         "validate a parameter file and print it in SI units",
    cli_params_usage, KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV,
    KIWI_FORMAT_TEXT, KIWI_OPT_PARAMS,
    cli_params_run,   0};
