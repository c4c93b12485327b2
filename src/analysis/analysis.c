/*
 * The analyses' shared options and checks (analysis_common.h), and
 * kiwi_analysis_options_init: options, opening checks, the column-major
 * copy of a system.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/analysis_common.h"
#include "base/error.h"
#include "numeric/dense.h"
#include "numeric/balance.h"
#include "numeric/slicot.h"
#include "kiwi/analysis.h"

int kiwi__resolve_options(const kiwi_analysis_options *given,
                          kiwi_analysis_options *resolved, const char *who,
                          kiwi_error *err) {
  kiwi_analysis_options defaults = KIWI_ANALYSIS_OPTIONS_INIT;
  if (given == NULL) {
    given = &defaults;
  }
  int status =
      kiwi__check_version(given->version, KIWI_ANALYSIS_OPTIONS_VERSION,
                          "kiwi_analysis_options", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  const double tols[2] = {given->rank_tol, given->boundary_tol};
  const char *names[2] = {"rank_tol", "boundary_tol"};
  for (int k = 0; k < 2; ++k) {
    if (!isfinite(tols[k]) || tols[k] >= 1.0) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: options->%s = %g: must be finite and < 1", who,
                        names[k], tols[k]);
    }
  }
  *resolved = *given;
  if (resolved->boundary_tol <= 0.0) {
    resolved->boundary_tol = 1e-9;
  }
  if (resolved->rank_tol <= 0.0) {
    resolved->rank_tol = KIWI_RANK_TOL_DEFAULT;
  }
  return KIWI_OK;
}

int kiwi_analysis_options_init(kiwi_analysis_options *options,
                               unsigned version) {
  static const kiwi_analysis_options defaults = KIWI_ANALYSIS_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_ANALYSIS_OPTIONS_VERSION,
                              "kiwi_analysis_options",
                              "kiwi_analysis_options_init");
}

int kiwi__analysis_begin(const kiwi_lti *sys, const void *out, const char *what,
                         const kiwi_analysis_options *given,
                         kiwi_analysis_options *opt, const char *who,
                         kiwi_error *err) {
  if (sys == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: sys is NULL", who);
  }
  if (out == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who, what);
  }
  return kiwi__resolve_options(given, opt, who, err);
}

int kiwi__need_system(const kiwi_lti *sys, const char *who, kiwi_error *err) {
  if (sys == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: sys is NULL", who);
  }
  return KIWI_OK;
}

int kiwi__system_colmajor(const kiwi_lti *sys, int balance, kiwi__colsys *out,
                          const char *who, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  out->n = n;
  out->m = m;
  out->p = p;
  out->block = malloc((n * n + n * m + p * n + p * m + 1) * sizeof(double));
  if (out->block == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  out->a = out->block;
  out->b = out->a + n * n;
  out->c = out->b + n * m;
  out->d = out->c + p * n;
  kiwi__to_colmajor(kiwi_lti_data(sys, KIWI_LTI_A), n, n, out->a, n);
  kiwi__to_colmajor(kiwi_lti_data(sys, KIWI_LTI_B), n, m, out->b, n);
  kiwi__to_colmajor(kiwi_lti_data(sys, KIWI_LTI_C), p, n, out->c, p);
  kiwi__to_colmajor(kiwi_lti_data(sys, KIWI_LTI_D), p, m, out->d, p);
  if (balance && n > 0) {
    double *scale = malloc(n * sizeof(double));
    if (scale == NULL) {
      kiwi__system_free(out);
      return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
    }
    kiwi__fint info =
        kiwi__balance('A', n, m, p, out->a, n, out->b, n, out->c, p, scale);
    free(scale);
    if (info != 0) {
      kiwi__system_free(out);
      return kiwi__fail(err, KIWI_ENUMERIC, "%s: balancing failed (info = %d)",
                        who, info);
    }
  }
  return KIWI_OK;
}

void kiwi__system_free(kiwi__colsys *sys) {
  free(sys->block);
  sys->block = NULL;
}
