/*
 * kiwi: the command-line face of libkiwidrive. `kiwi COMMAND [OPTIONS]`.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "kiwi.h"

static const kiwi_cli_command *const kiwi_cli_commands[] = {
    &kiwi_cli_model,    &kiwi_cli_params,   &kiwi_cli_analyze,
    &kiwi_cli_tf,       &kiwi_cli_zpk,      &kiwi_cli_bode,
    &kiwi_cli_nyquist,  &kiwi_cli_c2d,      &kiwi_cli_d2c,
    &kiwi_cli_step,     &kiwi_cli_impulse,  &kiwi_cli_sim,
    &kiwi_cli_live,     &kiwi_cli_plot,     &kiwi_cli_lqr,
    &kiwi_cli_kalman,   &kiwi_cli_place,    &kiwi_cli_margin,
    &kiwi_cli_norm,     &kiwi_cli_feedback, &kiwi_cli_loop,
    &kiwi_cli_body_law, &kiwi_cli_fit,      &kiwi_cli_validate,
    &kiwi_cli_crossval, &kiwi_cli_timing,   &kiwi_cli_slip,
    &kiwi_cli_ident,    &kiwi_cli_sweep};
#define KIWI_CLI_COMMAND_COUNT                                                 \
  (sizeof kiwi_cli_commands / sizeof kiwi_cli_commands[0])

static void kiwi_cli_help(FILE *out) {
  fprintf(out,
          "Usage: kiwi COMMAND [OPTIONS]\n"
          "\n"
          "Models the drivetrain of a three-omni-wheel (Kiwi drive) robot\n"
          "(libkiwidrive %s, after Raj & Czmerk).\n"
          "\n"
          "Commands:\n",
          kiwi_version_string());
  for (size_t k = 0; k < KIWI_CLI_COMMAND_COUNT; ++k) {
    fprintf(out, "  %-8s %s\n", kiwi_cli_commands[k]->name,
            kiwi_cli_commands[k]->summary);
  }
  fputs(
      "\n"
      "Every command takes --params FILE (default: the built-in MOGI Ethon);\n"
      "all but params and body-law take --system FILE.json (any state-space\n"
      "system) in its place; '-' reads either from standard input.\n"
      "'kiwi COMMAND --help' explains a command; 'kiwi --version' prints\n"
      "the version.\n"
      "\n"
      "Limits: systems of up to 4096 states, inputs and outputs; the commands\n"
      "that reduce A densely (all but model and params) up to 1000 states\n"
      "(about 10 s); parameter files up to 1 MiB, --system JSON up to 64 MiB\n"
      "(4096 entries an array), --input tables up to 1e7 rows of 1 MiB.\n"
      "Inputs must be regular files or '-'.\n"
      "Exit status: 0 success, 1 numerical failure or an output that could\n"
      "not be written, 2 bad input or usage.\n",
      out);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    kiwi_cli_help(stderr);
    return KIWI_EXIT_USAGE;
  }
  const char *name = argv[1];
  if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 ||
      strcmp(name, "help") == 0) {
    kiwi_cli_help(stdout);
    return kiwi_cli_finish();
  }
  if (strcmp(name, "--version") == 0) {
    printf("kiwi (libkiwidrive) %s\n", kiwi_version_string());
    return kiwi_cli_finish();
  }
  for (size_t k = 0; k < KIWI_CLI_COMMAND_COUNT; ++k) {
    const kiwi_cli_command *command = kiwi_cli_commands[k];
    if (strcmp(name, command->name) == 0) {
      kiwi_cli_options options;
      int status = kiwi_cli_parse(command, argc - 1, argv + 1, &options);
      if (status >= 0) {
        return options.help ? kiwi_cli_finish() : status;
      }
      return command->run(&options);
    }
  }
  fprintf(stderr, "kiwi: unknown command '%s'\nTry 'kiwi --help'.\n", name);
  return KIWI_EXIT_USAGE;
}
