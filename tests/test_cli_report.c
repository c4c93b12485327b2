/*
 * `kiwi report`: the page of the built-in Ethon, of every shipped robot
 * file, of a user's JSON system, of two robots side by side and with
 * measured runs, checked for its
 * structure as text (every section, a figure per kind with inline SVG, a
 * caption and a text alternative, tables with headers, nothing fetched from
 * elsewhere), the library's numbers on it, and the bad requests (tests/report/
 * browser_check.py opens the same pages in Chromium in its CI stage).
 */
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "test_util.h"
#include "needs_slicot.h"

static size_t count_of(const char *text, const char *needle) {
  size_t n = 0;
  for (const char *at = strstr(text, needle); at != NULL;
       at = strstr(at + 1, needle)) {
    ++n;
  }
  return n;
}

/* The page written by `kiwi report ARGS --out T/NAME`, read back. */
static char *report(const char *args, const char *name) {
  char command[1024];
  snprintf(command, sizeof command, "report %s --out %s/%s", args,
           KIWI_TEST_TMP, name);
  run r = kiwi(command);
  if (r.status != 0) {
    print_error("%s\n", r.err);
  }
  assert_int_equal(r.status, 0);
  assert_message_has(r.err, "kiwi report: wrote");
  run_free(&r);
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", KIWI_TEST_TMP, name);
  char *page = slurp(path);
  assert_non_null(page);
  return page;
}

static void structure_of(const char *page, int has_params, size_t figures) {
  static const char *const sections[] = {"model", "structure", "transfer",
                                         "time",  "frequency", "sampled"};
  assert_true(strncmp(page, "<!DOCTYPE html>", 15) == 0);
  for (size_t k = 0; k < sizeof sections / sizeof sections[0]; ++k) {
    char id[64];
    snprintf(id, sizeof id, "<section id=\"%s\">", sections[k]);
    assert_message_has(page, id);
  }
  assert_int_equal(count_of(page, "<section id=\"parameters\">"),
                   has_params ? 1 : 0);
  assert_int_equal(count_of(page, "<figure id="), figures);
  assert_int_equal(count_of(page, "<figcaption>"), figures);
  assert_int_equal(count_of(page, "role=\"img\" aria-label="), figures);
  assert_int_equal(count_of(page, "<table>"), count_of(page, "<caption>"));
  assert_true(count_of(page, "<th") > count_of(page, "<table>"));
  /* nothing the page would fetch */
  assert_null(strstr(page, "<script"));
  assert_null(strstr(page, "<link"));
  assert_null(strstr(page, " src="));
  assert_null(strstr(page, "<img"));
  assert_message_has(page, "</html>\n");
}

static void ethon_page(void **state) {
  (void)state;
  KIWI_TEST_NEEDS_SLICOT(); /* zeros and transfer functions */
  char *page = report("", "ethon.html");
  structure_of(page, 1, 6);
  assert_message_has(page, "<th scope=\"row\">m_r</th><td>40</td>");
  assert_message_has(page, "A continuous system of 9 states, 3 inputs and "
                           "12 outputs");
  assert_message_has(page, "<title>Step responses</title>");
  assert_message_has(page, "<th scope=\"row\">zoh</th>");
  assert_message_has(page, "<caption>Ad (zoh)</caption>");
  /* wheel 2 drives along eta alone: no path from u_2 to v_xi */
  assert_message_has(page, "<th scope=\"row\">v_xi / u_2</th><td colspan="
                           "\"5\" class=\"zero\">0: structurally zero");
  free(page);
}

/* Every shipped robot's page. */
static void every_robot_file(void **state) {
  (void)state;
  KIWI_TEST_NEEDS_SLICOT(); /* zeros and transfer functions */
  static const char *const files[] = {
      "robotino2-fitted.csv", "youbot-base.csv", "omni4-x.csv",
      "kiwi-unequal.csv",     "robotino4.csv",   "udea-kiwi-fitted.csv"};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
    char args[256];
    snprintf(args, sizeof args, "--params params/%s", files[k]);
    char *page = report(args, "robot.html");
    structure_of(page, 1, 6);
    free(page);
  }
}

static void json_system_page(void **state) {
  (void)state;
  KIWI_TEST_NEEDS_SLICOT(); /* zeros and transfer functions */
  const char *json =
      scratch("second.json", "{\"A\": [[-1, 0], [1, -2]], \"B\": [[1], [0]], "
                             "\"C\": [[0, 1]], \"D\": [[0]]}\n");
  char args[512];
  snprintf(args, sizeof args, "--system %s --ts 0.1", json);
  char *page = report(args, "system.html");
  structure_of(page, 0, 6);
  assert_message_has(page, "A continuous system of 2 states, 1 inputs");
  assert_message_has(page, "Sampled at 0.1 s");
  free(page);
}

/* Two robots side by side: one parameters table with both values and the
 * rows that differ marked, each section for both, each figure twice. */
static void two_robots_side_by_side(void **state) {
  (void)state;
  KIWI_TEST_NEEDS_SLICOT();
  char *page = report("--compare params/robotino2-fitted.csv", "two.html");
  structure_of(page, 1, 12);
  assert_message_has(page, "<th scope=\"col\">value, A</th><th "
                           "scope=\"col\">value, B</th>");
  assert_message_has(page, "<tr class=\"differs\"><th scope=\"row\">m_r</th>"
                           "<td>40</td><td>11</td>");
  assert_message_has(page, "<h3>Robot B: params/robotino2-fitted.csv</h3>");
  assert_int_equal(count_of(page, "<div class=\"pair\">"), 6);
  assert_message_has(page, "<title>Bode diagram of robot B</title>");
  free(page);
  /* a system beside a robot: the parameters of the robot alone */
  run r = kiwi("model --params params/youbot-base.csv --format json");
  assert_int_equal(r.status, 0);
  const char *json = scratch("youbot.json", r.out);
  run_free(&r);
  char args[512];
  snprintf(args, sizeof args, "--compare %s", json);
  page = report(args, "mixed.html");
  structure_of(page, 1, 12);
  assert_message_has(page, "of 10 states, 4 inputs and 15 outputs");
  free(page);
}

/* Measured runs: each one's errors as kiwi validate gives them, and its
 * figure; the udea-kiwi logs recognised as there (no currents). */
static void validation_against_runs(void **state) {
  (void)state;
  KIWI_TEST_NEEDS_SLICOT();
  char *page = report("--params params/udea-kiwi-fitted.csv --data "
                      "data/udea-kiwi/exp2.txt,data/udea-kiwi/exp4.txt",
                      "runs.html");
  structure_of(page, 1, 8);
  assert_message_has(page, "<section id=\"validation\">");
  assert_message_has(page, "<a href=\"#validation\">");
  /* the shipped file on exp2 and exp4: docs/validation.md part 2 */
  assert_message_has(page, "no currents logged; the wheel angles (the speeds "
                           "integrated) 15.27 %");
  assert_message_has(page, "integrated) 6.60 %");
  assert_message_has(page, "<figure id=\"figure-validate-2\">");
  free(page);
}

/* The body-velocity law: its size, the loop-at-a-time margins at each of
 * the plant's inputs (the Ethon's three loops alike by symmetry), and
 * the closed-loop figure. */
static void designed_law(void **state) {
  (void)state;
  KIWI_TEST_NEEDS_SLICOT();
  char *page = report("--law lqi --ts 0.01", "law.html");
  structure_of(page, 1, 7);
  assert_message_has(page, "<section id=\"law\">");
  assert_message_has(page, "The lqi law at ts = 0.01 s: 3 states, 15 inputs");
  const char *row = strstr(page, "<tr><th scope=\"row\">u_1</th><td>");
  assert_non_null(row);
  double gm = 0, wg = 0, pm = 0;
  assert_int_equal(sscanf(row,
                          "<tr><th scope=\"row\">u_1</th><td>%lf</td>"
                          "<td>%lf</td><td>%lf</td>",
                          &gm, &wg, &pm),
                   3);
  assert_true(gm > 6.0 && pm > 45.0 && pm < 180.0);
  assert_close(wg, M_PI / 0.01, 1e-3); /* the crossing at Nyquist */
  assert_message_has(page, "<tr><th scope=\"row\">u_3</th><td>");
  assert_message_has(page, "<figure id=\"figure-loop\">");
  free(page);
}

static void bad_requests(void **state) {
  (void)state;
  static const cli_case cases[] = {
      {"report", "--out"},
      {"report --out", "--out"},
      {"report --out r.html --ts 0", "--ts needs a sampling time > 0"},
      {"report --out r.html --params nonesuch.csv", "nonesuch.csv"},
      {"report --out r.html --compare nonesuch.csv", "nonesuch.csv"},
      {"report --out r.html --compare", "--compare"},
      {"report --out r.html --data nonesuch.txt", "nonesuch.txt"},
      {"report --out r.html --law pid", "--law is pi, lqi or lqg"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
  run r = kiwi("report --out /nonexistent-folder/r.html");
  assert_int_not_equal(r.status, 0);
  assert_message_has(r.err, "/nonexistent-folder/r.html");
  run_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ethon_page),
      cmocka_unit_test(every_robot_file),
      cmocka_unit_test(json_system_page),
      cmocka_unit_test(two_robots_side_by_side),
      cmocka_unit_test(validation_against_runs),
      cmocka_unit_test(designed_law),
      cmocka_unit_test(bad_requests),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
