/*
 * The API of kiwi/sampling.h: the method names, the options, the checks
 * and kiwi_lti_c2d (which hands the matrices to the method's function
 * in c2d_methods.c, or to c2d_matched.c).
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "numeric/dense.h"
#include "sampling/sampling_internal.h"
#include "base/constants.h"
#include "base/error.h"
#include "kiwi/sampling.h"
#include "lti/lti_internal.h"

static const char *const kiwi__method_names[8] = {
    "zoh",     "foh",     "tustin", "prewarp",
    "matched", "impulse", "euler",  "backward"};

const char *kiwi_c2d_method_name(kiwi_c2d_method method) {
  return (unsigned)method < 8 ? kiwi__method_names[method] : "unknown";
}

int kiwi_c2d_method_parse(const char *name, kiwi_c2d_method *method,
                          kiwi_error *err) {
  KIWI__REQUIRE(method, "kiwi_c2d_method_parse", err);
  for (int k = 0; name != NULL && k < 8; ++k) {
    if (strcmp(name, kiwi__method_names[k]) == 0) {
      *method = (kiwi_c2d_method)k;
      return KIWI_OK;
    }
  }
  return kiwi__fail(err, KIWI_EARG,
                    "unknown discretisation method '%s' (use zoh, foh, "
                    "tustin, prewarp, matched, impulse, euler or backward)",
                    name != NULL ? name : "(null)");
}

int kiwi_c2d_options_init(kiwi_c2d_options *options, unsigned version) {
  static const kiwi_c2d_options defaults = KIWI_C2D_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_C2D_OPTIONS_VERSION, "kiwi_c2d_options",
                              "kiwi_c2d_options_init");
}

int kiwi__check_c2d_options(const kiwi_c2d_options *opt, double ts,
                            const char *who, kiwi_error *err) {
  int status = kiwi__check_version(opt->version, KIWI_C2D_OPTIONS_VERSION,
                                   "kiwi_c2d_options", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if ((unsigned)opt->method >= 8) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: options->method = %d is not a "
                      "method",
                      who, (int)opt->method);
  }
  if (opt->method == KIWI_C2D_PREWARP &&
      !(isfinite(opt->prewarp) && opt->prewarp > 0.0 &&
        opt->prewarp * ts < KIWI__PI)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: prewarp frequency w0 = %g rad/s: need 0 < w0 < "
                      "pi/ts = %g rad/s",
                      who, opt->prewarp, KIWI__PI / ts);
  }
  return KIWI_OK;
}

static int kiwi__check_c2d(const kiwi_lti *sys, double ts,
                           const kiwi_c2d_options *opt, const char *who,
                           kiwi_error *err) {
  KIWI__REQUIRE(sys, who, err);
  if (kiwi_lti_ts(sys) != 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system is already discrete (ts = %g s)", who,
                      kiwi_lti_ts(sys));
  }
  if (!isfinite(ts) || ts < KIWI_LTI_MIN_TS) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: ts = %g: the sampling time must be a finite "
                      "number of seconds >= %g",
                      who, ts, KIWI_LTI_MIN_TS);
  }
  return kiwi__check_c2d_options(opt, ts, who, err);
}

int kiwi_lti_c2d(kiwi_lti **out, const kiwi_lti *sys, double ts,
                 const kiwi_c2d_options *options, kiwi_error *err) {
  const char *who = "kiwi_lti_c2d";
  KIWI__BEGIN_CREATE(out, who, err);
  kiwi_c2d_options defaults = KIWI_C2D_OPTIONS_INIT;
  const kiwi_c2d_options *opt = options != NULL ? options : &defaults;
  int status = kiwi__check_c2d(sys, ts, opt, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  if (n == 0) { /* a static gain: the same D for every method */
    return kiwi__c2d_finish(out, sys, 0, ts, NULL, NULL, NULL,
                            kiwi_lti_data(sys, KIWI_LTI_D), 0, who, err);
  }
  if (opt->method == KIWI_C2D_MATCHED) {
    return kiwi__c2d_matched(out, sys, ts, who, err);
  }
  double *work = malloc((n * n + n * m + p * n + p * m) * sizeof(double));
  if (work == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  kiwi__c2d_job job = {kiwi_lti_data(sys, KIWI_LTI_A),
                       kiwi_lti_data(sys, KIWI_LTI_B),
                       kiwi_lti_data(sys, KIWI_LTI_C),
                       kiwi_lti_data(sys, KIWI_LTI_D),
                       n,
                       m,
                       p,
                       ts,
                       opt->prewarp,
                       opt->method,
                       work,
                       work + n * n,
                       work + n * n + n * m,
                       work + n * n + n * m + p * n,
                       0,
                       who,
                       err};
  memcpy(job.Cd, job.C, p * n * sizeof(double));
  memcpy(job.Dd, job.D, p * m * sizeof(double));
  status = kiwi__c2d_method_table[opt->method](&job);
  if (status == KIWI_OK) {
    status = kiwi__c2d_finish(out, sys, n, ts, job.Ad, job.Bd, job.Cd, job.Dd,
                              job.keep_states, who, err);
  }
  free(work);
  return status;
}
