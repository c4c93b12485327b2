/*
 * Dense helpers for the analysis routines (see dense.h).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dense.h"
#include "error.h"
#include "slicot.h"

void kiwi__to_colmajor(const double *row_major, size_t rows, size_t cols,
                       double *col_major, size_t ld) {
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) {
      col_major[j * ld + i] = row_major[i * cols + j];
    }
  }
}

static int kiwi__compare_complex(const void *a, const void *b) {
  const double *x = a, *y = b;
  if (x[0] != y[0]) {
    return x[0] < y[0] ? -1 : 1;
  }
  return (x[1] > y[1]) - (x[1] < y[1]);
}

void kiwi__sort_complex(double *pairs, size_t count) {
  qsort(pairs, count, 2 * sizeof(double), kiwi__compare_complex);
}

int kiwi__resolve_options(const kiwi_analysis_options *given,
                          kiwi_analysis_options *resolved, const char *who,
                          kiwi_error *err) {
  kiwi_analysis_options defaults = KIWI_ANALYSIS_OPTIONS_INIT;
  if (given == NULL) {
    given = &defaults;
  }
  if (given->version != KIWI_ANALYSIS_OPTIONS_VERSION) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: options->version = %u: expected %u "
                      "(start from KIWI_ANALYSIS_OPTIONS_INIT)",
                      who, given->version, KIWI_ANALYSIS_OPTIONS_VERSION);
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

void kiwi_analysis_options_init(kiwi_analysis_options *options) {
  if (options != NULL) {
    kiwi_analysis_options defaults = KIWI_ANALYSIS_OPTIONS_INIT;
    *options = defaults;
  }
}

int kiwi__analysis_begin(const kiwi_lti *sys, const void *out,
                         const char *what, const kiwi_analysis_options *given,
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
  size_t n = kiwi_lti_states(sys), m = kiwi_lti_inputs(sys),
         p = kiwi_lti_outputs(sys);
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
    kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, fp = (kiwi__fint)p;
    kiwi__fint info = 0;
    double maxred = 0.0; /* TB01ID's default bound on the norm reduction */
    double *scale = malloc(n * sizeof(double));
    if (scale == NULL) {
      kiwi__system_free(out);
      return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace",
                        who);
    }
    tb01id_("A", &fn, &fm, &fp, &maxred, out->a, &fn, out->b, &fn, out->c,
            &fp, scale, &info, 1);
    free(scale);
    if (info != 0) {
      kiwi__system_free(out);
      return kiwi__fail(err, KIWI_ENUMERIC, "%s: SLICOT TB01ID info = %d",
                        who, info);
    }
  }
  return KIWI_OK;
}

void kiwi__system_free(kiwi__colsys *sys) {
  free(sys->block);
  sys->block = NULL;
}

int kiwi__eigenvalues(double *a, size_t order, size_t ld, double *pairs,
                      const char *who, kiwi_error *err) {
  if (order == 0) {
    return KIWI_OK;
  }
  double *wr = malloc(2 * order * sizeof(double));
  if (wr == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *wi = wr + order;
  lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N',
                                  (lapack_int)order, a, (lapack_int)ld, wr, wi,
                                  NULL, 1, NULL, 1);
  if (info == 0) {
    for (size_t k = 0; k < order; ++k) {
      pairs[2 * k] = wr[k];
      pairs[2 * k + 1] = wi[k];
    }
    kiwi__sort_complex(pairs, order);
  }
  free(wr);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the QR algorithm (LAPACK dgeev) did not converge "
                      "(info = %d)",
                      who, (int)info);
  }
  return KIWI_OK;
}

int kiwi__boundary_margin(const kiwi_lti *sys,
                          const kiwi_analysis_options *opt, double *poles,
                          double *margin, double *radius, const char *who,
                          kiwi_error *err) {
  size_t n = kiwi_lti_states(sys);
  double *pairs = poles != NULL ? poles : malloc((2 * n + 1) * sizeof(double));
  if (pairs == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  int status = kiwi_lti_poles(sys, pairs, n, err);
  double rho = 0.0;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    rho = fmax(rho, hypot(pairs[2 * k], pairs[2 * k + 1]));
  }
  if (pairs != poles) {
    free(pairs);
  }
  if (status == KIWI_OK) {
    *margin = kiwi_lti_ts(sys) > 0.0 ? opt->boundary_tol
                                     : opt->boundary_tol * fmax(1.0, rho);
    if (radius != NULL) {
      *radius = rho;
    }
  }
  return status;
}

void kiwi__poly_from_roots(const double *roots, size_t count, double scale,
                           double *coefficients, double *work) {
  work[0] = 1.0;
  work[1] = 0.0;
  for (size_t k = 0; k < count; ++k) { /* multiply by (s - r_k) */
    double rr = roots[2 * k], ri = roots[2 * k + 1];
    work[2 * (k + 1)] = 0.0;
    work[2 * (k + 1) + 1] = 0.0;
    for (size_t c = k + 1; c >= 1; --c) { /* c_new[c] = c[c] - r c[c-1] */
      double pr = work[2 * (c - 1)], pi = work[2 * (c - 1) + 1];
      work[2 * c] -= rr * pr - ri * pi;
      work[2 * c + 1] -= rr * pi + ri * pr;
    }
  }
  for (size_t c = 0; c <= count; ++c) {
    coefficients[c] = scale * work[2 * c];
  }
}
