/*
 * `kiwi export ros2`: the parameter YAML of ros2_controllers'
 * omni_wheel_drive_controller (N omni wheels, equally spaced, each driving
 * clockwise about the centre: w_i = (sin(t_i) v_x - cos(t_i) v_y - R omega)
 * / r with t_i = wheel_offset + 2 pi i / N) or mecanum_drive_controller
 * (four mecanum wheels about a centre: FL = (v_x - v_y - k omega) / r, FR =
 * (v_x + v_y + k omega) / r, RR = (v_x - v_y + k omega) / r, RL = (v_x +
 * v_y - k omega) / r with k = l_x + l_y, after its base_frame_offset), for
 * a layout those formulas describe exactly; exit 2 naming what differs
 * otherwise.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* Two lengths or angles equal to rounding. */
#define CLI_SAME(a, b) (fabs((a) - (b)) <= 1e-9 * fmax(1.0, fabs(b)))

#define CLI_PI 3.14159265358979323846

/* The angle in [0, 2 pi). */
static double cli_turn(double angle) {
  double a = fmod(angle, 2.0 * CLI_PI);
  return a < 0.0 ? a + 2.0 * CLI_PI : a;
}

static int cli_same_angle(double a, double b) {
  double d = cli_turn(a - b);
  return d <= 1e-9 || 2.0 * CLI_PI - d <= 1e-9;
}

typedef struct cli_layout {
  size_t n;
  kiwi_wheel wheel[KIWI_LAYOUT_MAX_WHEELS];
} cli_layout;

static int cli_layout_read(const kiwi_params *params, cli_layout *l,
                           kiwi_error *err) {
  l->n = kiwi_layout_wheel_count(params);
  int status = KIWI_OK;
  for (size_t i = 0; i < l->n && status == KIWI_OK; ++i) {
    status = kiwi_layout_wheel(params, i, &l->wheel[i], err);
  }
  return status;
}

/* The omni controller's layout: 0 with the wheels in its order (from
 * wheel 1, anti-clockwise) in order[], or -1 with why[] set. */
static int cli_omni_fits(const cli_layout *l, size_t *order, char *why,
                         size_t capacity) {
  const kiwi_wheel *w0 = &l->wheel[0];
  double radius = hypot(w0->x, w0->y), offset = atan2(w0->y, w0->x);
  for (size_t i = 0; i < l->n; ++i) {
    const kiwi_wheel *w = &l->wheel[i];
    double angle = atan2(w->y, w->x);
    if (w->gamma != 0.0) {
      snprintf(why, capacity, "wheel %zu is a mecanum wheel (gamma %.6g deg)",
               i + 1, w->gamma * 180.0 / CLI_PI);
      return -1;
    }
    if (!CLI_SAME(w->r, w0->r) || !CLI_SAME(hypot(w->x, w->y), radius)) {
      snprintf(why, capacity,
               "wheel %zu has another radius or distance from the centre "
               "than wheel 1 (the controller has one robot_radius and one "
               "wheel_radius)",
               i + 1);
      return -1;
    }
    if (!cli_same_angle(w->drive, angle - CLI_PI / 2.0)) {
      snprintf(why, capacity,
               "wheel %zu does not drive clockwise about the centre (drive "
               "%.6g deg at %.6g deg; the controller's wheels all do)",
               i + 1, w->drive * 180.0 / CLI_PI, angle * 180.0 / CLI_PI);
      return -1;
    }
    double step = cli_turn(angle - offset) / (2.0 * CLI_PI / (double)l->n);
    size_t slot = (size_t)nearbyint(step) % l->n;
    if (fabs(step - nearbyint(step)) > 1e-9) {
      snprintf(why, capacity,
               "the wheels are not equally spaced (wheel %zu is %.6g deg from "
               "wheel 1; the controller spaces %zu wheels %.6g deg apart)",
               i + 1, cli_turn(angle - offset) * 180.0 / CLI_PI, l->n,
               360.0 / (double)l->n);
      return -1;
    }
    order[slot] = i;
  }
  return 0;
}

/* The mecanum controller's four wheels (FL, FR, RR, RL) about their
 * centre (cx, cy): 0, or -1 with why[] set. */
static int cli_mecanum_fits(const cli_layout *l, size_t *order, double *cx,
                            double *cy, char *why, size_t capacity) {
  if (l->n != 4) {
    snprintf(why, capacity, "%zu wheels (the controller has four)", l->n);
    return -1;
  }
  *cx = *cy = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    *cx += l->wheel[i].x / 4.0;
    *cy += l->wheel[i].y / 4.0;
  }
  /* FL (+, +) gamma -45, FR (+, -) +45, RR (-, -) -45, RL (-, +) +45 */
  static const double sx[4] = {1, 1, -1, -1}, sy[4] = {1, -1, -1, 1};
  static const double gamma[4] = {-45, 45, -45, 45};
  const kiwi_wheel *w0 = &l->wheel[0];
  double lx = fabs(w0->x - *cx), ly = fabs(w0->y - *cy);
  for (size_t i = 0; i < 4; ++i) {
    const kiwi_wheel *w = &l->wheel[i];
    double dx = w->x - *cx, dy = w->y - *cy;
    size_t slot = 0;
    while (slot < 4 && !(dx * sx[slot] > 0.0 && dy * sy[slot] > 0.0)) {
      ++slot;
    }
    if (slot == 4 || !CLI_SAME(fabs(dx), lx) || !CLI_SAME(fabs(dy), ly)) {
      snprintf(why, capacity,
               "wheel %zu is not at a corner of a rectangle about the wheels' "
               "centre",
               i + 1);
      return -1;
    }
    if (!cli_same_angle(w->drive, 0.0) ||
        !CLI_SAME(w->gamma * 180.0 / CLI_PI, gamma[slot]) ||
        !CLI_SAME(w->r, w0->r)) {
      snprintf(why, capacity,
               "wheel %zu does not drive along x with rollers at %+.0f deg "
               "and wheel 1's radius, as the controller's wheel there does",
               i + 1, gamma[slot]);
      return -1;
    }
    order[slot] = i;
  }
  return 0;
}

/* A YAML double that ROS 2 reads as a double: with a decimal point. */
static void cli_yaml_double(const char *key, double value, int indent) {
  char text[40];
  snprintf(text, sizeof text, "%.17g", value + 0.0);
  int plain = strpbrk(text, ".en") == NULL; /* 0, 12: add ".0" */
  printf("%*s%s: %s%s\n", indent, "", key, text, plain ? ".0" : "");
}

static void cli_ros2_omni(const cli_layout *l, const size_t *order,
                          const char *source) {
  const kiwi_wheel *w0 = &l->wheel[order[0]];
  printf("# ros2_controllers omni_wheel_drive_controller, from %s\n"
         "# (kiwi export ros2; wheel names are the layout's numbering)\n"
         "omni_wheel_drive_controller:\n"
         "  ros__parameters:\n"
         "    wheel_names: [",
         source);
  for (size_t k = 0; k < l->n; ++k) {
    printf("%s\"wheel_%zu\"", k > 0 ? ", " : "", order[k] + 1);
  }
  printf("]\n");
  cli_yaml_double("wheel_offset", atan2(w0->y, w0->x), 4);
  cli_yaml_double("robot_radius", hypot(w0->x, w0->y), 4);
  cli_yaml_double("wheel_radius", w0->r, 4);
}

static void cli_ros2_mecanum(const cli_layout *l, const size_t *order,
                             double cx, double cy, const char *source) {
  static const char *const corner[4] = {"front_left", "front_right",
                                        "rear_right", "rear_left"};
  const kiwi_wheel *fl = &l->wheel[order[0]];
  double k = fabs(fl->x - cx) + fabs(fl->y - cy);
  printf("# ros2_controllers mecanum_drive_controller, from %s\n"
         "# (kiwi export ros2; wheel names are the layout's numbering;\n"
         "# wheels_k is the older name of the sum of projections)\n"
         "mecanum_drive_controller:\n"
         "  ros__parameters:\n",
         source);
  for (size_t c = 0; c < 4; ++c) {
    printf("    %s_wheel_command_joint_name: \"wheel_%zu\"\n", corner[c],
           order[c] + 1);
  }
  printf("    kinematics:\n"
         "      base_frame_offset:\n");
  cli_yaml_double("x", -cx, 8);
  cli_yaml_double("y", -cy, 8);
  cli_yaml_double("theta", 0.0, 8);
  cli_yaml_double("wheels_radius", fl->r, 6);
  cli_yaml_double("sum_of_robot_center_projection_on_X_Y_axis", k, 6);
  cli_yaml_double("wheels_k", k, 6);
}

static int cli_export_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  if (strcmp(options->spec_path, "ros2") != 0) {
    char shown[64];
    fprintf(stderr,
            "kiwi export: %s: the targets are ros2\nTry 'kiwi export "
            "--help'.\n",
            cli_quote(shown, sizeof shown, options->spec_path,
                      strlen(options->spec_path)));
    return KIWI_EXIT_USAGE;
  }
  kiwi_params *params = NULL;
  cli_layout l;
  int status = cli_load_params(options, &params, &err);
  double H[3 * KIWI_LAYOUT_MAX_WHEELS];
  if (status == KIWI_OK) { /* refuses a layout of rank < 3 */
    status = kiwi_layout_jacobian(params, H, sizeof H / sizeof H[0], &err);
  }
  if (status == KIWI_OK) {
    status = cli_layout_read(params, &l, &err);
  }
  kiwi_params_free(params);
  if (status != KIWI_OK) {
    return cli_fail(&err, status);
  }
  size_t order[KIWI_LAYOUT_MAX_WHEELS];
  char omni[240], mecanum[240];
  double cx = 0.0, cy = 0.0;
  if (cli_omni_fits(&l, order, omni, sizeof omni) == 0) {
    cli_ros2_omni(&l, order, cli_source(options));
  } else if (cli_mecanum_fits(&l, order, &cx, &cy, mecanum, sizeof mecanum) ==
             0) {
    cli_ros2_mecanum(&l, order, cx, cy, cli_source(options));
  } else {
    return cli_fail(&err, cli_error(&err, KIWI_EARG,
                                    "%s: no ros2_controllers controller "
                                    "expresses this layout: "
                                    "omni_wheel_drive_controller: %s; "
                                    "mecanum_drive_controller: %s",
                                    cli_source(options), omni, mecanum));
  }
  return cli_finish();
}

static const cli_option cli_export_options[] = {
    CLI_OPT_PARAMS(0, "the robot's parameter file, a Kiwi or any layout "
                      "(default: the built-in MOGI Ethon)"),
    CLI_OPT_FORMAT("text, the only one (YAML)"),
};

const cli_command cli_export = {
    .name = "export",
    .summary = "the layout as a ros2_controllers parameter file (ros2)",
    .positional = "ros2",
    .intro = "Writes the parameter YAML of ros2_controllers' "
             "omni_wheel_drive_controller (wheel_names, wheel_offset, "
             "robot_radius, wheel_radius) for N omni wheels equally spaced "
             "at one distance, each driving clockwise about the centre; or "
             "of mecanum_drive_controller (the four wheels' joint names, "
             "kinematics.wheels_radius, "
             "kinematics.sum_of_robot_center_projection_on_X_Y_axis, also "
             "as wheels_k, and kinematics.base_frame_offset) for four "
             "mecanum wheels at the corners of a rectangle, driving along x "
             "with rollers at -45, +45, -45, +45 deg (front left, front "
             "right, rear right, rear left). The wheel speeds those "
             "controllers compute from the values equal the layout's own "
             "(kiwi/layout.h).",
    .outro = "A layout neither controller can express (unequal spacing or "
             "distances, mixed wheels, a wheel driving the other way) is "
             "refused with exit 2 and the reason for each.",
    .options = cli_export_options,
    .option_count = CLI_LENGTH(cli_export_options),
    .formats = KIWI_FORMAT_TEXT,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_export_run,
};
