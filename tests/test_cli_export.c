/*
 * `kiwi export ros2`: the YAML of ros2_controllers' omni and mecanum
 * controllers. Each shipped layout's exported values, put into the
 * controllers' own inverse kinematics (transcribed from
 * omni_wheel_drive_controller.cpp and mecanum_drive_controller.cpp), give
 * the wheel speeds of kiwi_layout_body_to_wheels; a layout neither
 * expresses is refused with the reason.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cli_run.h"
#include "kiwi.h"
#include "test_util.h"

/* The number after "KEY: " in the YAML. */
static double yaml_number(const char *yaml, const char *key) {
  char needle[96];
  snprintf(needle, sizeof needle, " %s: ", key);
  const char *at = strstr(yaml, needle);
  if (at == NULL) {
    print_error("no %s in:\n%s\n", key, yaml);
    fail();
  }
  return strtod(at + strlen(needle), NULL);
}

/* The wheel number (1-based) after "KEY: \"wheel_". */
static size_t yaml_wheel(const char *yaml, const char *key) {
  char needle[96];
  snprintf(needle, sizeof needle, " %s: \"wheel_", key);
  const char *at = strstr(yaml, needle);
  assert_non_null(at);
  return (size_t)strtoul(at + strlen(needle), NULL, 10);
}

static kiwi_params *load(const char *relative) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", KIWI_SOURCE_DIR, relative);
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_load(&p, path, NULL), KIWI_OK);
  return p;
}

static const double bodies[4][3] = {
    {0.3, 0, 0}, {0, -0.2, 0}, {0, 0, 1.1}, {0.12, 0.25, -0.7}};

/* omni_wheel_drive_controller: w_i = (sin(t) vx - cos(t) vy - R omega) / r,
 * t = wheel_offset + 2 pi i / N, for its wheel_names in order. */
static void omni_layouts_match_the_controller(void **state) {
  (void)state;
  const char *files[] = {"params/omni4-x.csv", "params/robotino4.csv",
                         "params/ethon.csv"};
  for (size_t f = 0; f < 3; ++f) {
    char args[256];
    snprintf(args, sizeof args, "export ros2 --params %s", files[f]);
    run r = kiwi(args);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "omni_wheel_drive_controller:\n"));
    double offset = yaml_number(r.out, "wheel_offset");
    double R = yaml_number(r.out, "robot_radius");
    double radius = yaml_number(r.out, "wheel_radius");
    kiwi_params *p = load(files[f]);
    size_t n = kiwi_layout_wheel_count(p);
    const char *names = strstr(r.out, "wheel_names: [");
    assert_non_null(names);
    size_t order[8];
    for (size_t k = 0; k < n; ++k) {
      names = strstr(names, "\"wheel_");
      assert_non_null(names);
      order[k] = (size_t)strtoul(names + 7, NULL, 10) - 1;
      names += 7;
    }
    for (size_t b = 0; b < 4; ++b) {
      double want[8];
      assert_int_equal(kiwi_layout_body_to_wheels(p, bodies[b], want, 8, NULL),
                       KIWI_OK);
      for (size_t k = 0; k < n; ++k) {
        double t = offset + 2.0 * M_PI * (double)k / (double)n;
        double ros =
            (sin(t) * bodies[b][0] - cos(t) * bodies[b][1] - bodies[b][2] * R) /
            radius;
        assert_close(ros, want[order[k]], 1e-12);
      }
    }
    kiwi_params_free(p);
    run_free(&r);
  }
}

static void mecanum_case(const char *file);

/* The youBot with its body origin 0.05 m behind and 0.02 m left of the
 * wheels' centre (the wheels at x + 0.05, y - 0.02), at path. */
static void write_shifted_youbot(const char *path) {
  char source[1024];
  snprintf(source, sizeof source, "%s/params/youbot-base.csv", KIWI_SOURCE_DIR);
  char *text = slurp(source);
  assert_non_null(text);
  FILE *out = fopen(path, "w");
  assert_non_null(out);
  for (char *line = strtok(text, "\n"); line != NULL;
       line = strtok(NULL, "\n")) {
    double v = 0.0;
    char rest[512];
    if (line[0] == 'x' && line[1] == '_' &&
        sscanf(line + 4, "%lf,%511[^\n]", &v, rest) == 2) {
      fprintf(out, "%.4s%.17g,%s\n", line, v + 0.05, rest);
    } else if (line[0] == 'y' && line[1] == '_' &&
               sscanf(line + 4, "%lf,%511[^\n]", &v, rest) == 2) {
      fprintf(out, "%.4s%.17g,%s\n", line, v - 0.02, rest);
    } else {
      fprintf(out, "%s\n", line);
    }
  }
  fclose(out);
  free(text);
}

/* mecanum_drive_controller, base_frame_offset (x, y) and theta 0: the
 * centre's velocity v + omega (y_o, -x_o), then FL, FR, RR, RL; for the
 * youBot and for it with the body origin off the wheels' centre. */
static void mecanum_layout_matches_the_controller(void **state) {
  (void)state;
  char shifted[1024];
  snprintf(shifted, sizeof shifted, "%s/youbot-shifted.csv", KIWI_TEST_TMP);
  write_shifted_youbot(shifted);
  for (int f = 0; f < 2; ++f) {
    mecanum_case(f == 0 ? "params/youbot-base.csv" : shifted);
  }
}

static void mecanum_case(const char *file) {
  char args[1200];
  snprintf(args, sizeof args, "export ros2 --params '%s'", file);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_non_null(strstr(r.out, "mecanum_drive_controller:\n"));
  double radius = yaml_number(r.out, "wheels_radius");
  double k = yaml_number(r.out, "sum_of_robot_center_projection_on_X_Y_axis");
  assert_close(yaml_number(r.out, "wheels_k"), k, 0.0);
  double ox = yaml_number(r.out, "x"), oy = yaml_number(r.out, "y");
  size_t fl = yaml_wheel(r.out, "front_left_wheel_command_joint_name");
  size_t fr = yaml_wheel(r.out, "front_right_wheel_command_joint_name");
  size_t rr = yaml_wheel(r.out, "rear_right_wheel_command_joint_name");
  size_t rl = yaml_wheel(r.out, "rear_left_wheel_command_joint_name");
  kiwi_params *p = NULL;
  char path[1200];
  snprintf(path, sizeof path, "%s%s%s", file[0] == '/' ? "" : KIWI_SOURCE_DIR,
           file[0] == '/' ? "" : "/", file);
  assert_int_equal(kiwi_params_load(&p, path, NULL), KIWI_OK);
  if (file[0] == '/') {
    assert_close(ox, -0.05, 1e-12);
    assert_close(oy, 0.02, 1e-12);
  }
  for (size_t b = 0; b < 4; ++b) {
    double want[4];
    assert_int_equal(kiwi_layout_body_to_wheels(p, bodies[b], want, 4, NULL),
                     KIWI_OK);
    double w = bodies[b][2];
    double vx = bodies[b][0] + oy * w, vy = bodies[b][1] - ox * w;
    assert_close((vx - vy - k * w) / radius, want[fl - 1], 1e-12);
    assert_close((vx + vy + k * w) / radius, want[fr - 1], 1e-12);
    assert_close((vx - vy + k * w) / radius, want[rr - 1], 1e-12);
    assert_close((vx + vy - k * w) / radius, want[rl - 1], 1e-12);
  }
  kiwi_params_free(p);
  run_free(&r);
}

/* Every double in the YAML has a decimal point (ROS 2 types parameters by
 * how they are written: 0 is an integer). */
static void yaml_doubles_are_doubles(void **state) {
  (void)state;
  run r = kiwi("export ros2 --params params/youbot-base.csv");
  assert_int_equal(r.status, 0);
  assert_non_null(strstr(r.out, "        x: 0.0\n"));
  assert_non_null(strstr(r.out, "        theta: 0.0\n"));
  run_free(&r);
}

static void layouts_the_controllers_cannot_express(void **state) {
  (void)state;
  static const cli_case cases[] = {
      {"export ros2 --params params/kiwi-unequal.csv",
       "omni_wheel_drive_controller: the wheels are not equally spaced (wheel "
       "2 is 135 deg from wheel 1"},
      {"export ros2 --params params/kiwi-unequal.csv",
       "mecanum_drive_controller: 3 wheels (the controller has four)"},
      {"export ros2 --params params/youbot-base.csv --format json",
       "unsupported --format"},
      {"export ros3", "the targets are ros2"},
      {"export", "kiwi export: ros2 is required"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    assert_exit_2(cases[k].args, cases[k].needle);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(omni_layouts_match_the_controller),
      cmocka_unit_test(mecanum_layout_matches_the_controller),
      cmocka_unit_test(yaml_doubles_are_doubles),
      cmocka_unit_test(layouts_the_controllers_cannot_express),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
