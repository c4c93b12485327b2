/*
 * Black-box identification by subspace methods (kiwi/subspace.h): SLICOT
 * IB01AD compresses the data (the Cholesky factor of the block Hankel
 * correlation, or QR when that is not positive definite) and gives the
 * singular values that reveal the order; IB01BD computes A, C, B and D.
 * Several experiments go through IB01AD as sequential, unconnected blocks
 * (BATCH F, I, .., L; CONCT N).
 *
 * Every argument SLICOT would refuse is checked here first: its refusal
 * goes through XERBLA, which stops the program.
 */
#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/subspace.h"
#include "numeric/dense.h"
#include "numeric/slicot.h"

#define KIWI__DEFAULT_BLOCK_ROWS 15u
#define KIWI__MAX_BLOCK_ROWS 200u
#define KIWI__MAX_SIGNALS 32u
#define KIWI__MAX_EXPERIMENTS 4096u
#define KIWI__INPUT_RANK_TOL 1e-10 /* relative singular value of the inputs */

/* IB01AD's SAVEd counters are process-wide: one identification at a time
 * goes through it. */
static pthread_mutex_t kiwi__ib01_lock = PTHREAD_MUTEX_INITIALIZER;

int kiwi_subspace_options_init(kiwi_subspace_options *options,
                               unsigned version) {
  static const kiwi_subspace_options defaults = KIWI_SUBSPACE_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_SUBSPACE_OPTIONS_VERSION,
                              "kiwi_subspace_options",
                              "kiwi_subspace_options_init");
}

/* The inputs vary: their deviations from their means over all the data
 * (total samples) have full column rank relative to the
 * inputs' own size `scale` (their largest singular value). A constant
 * input, or one that varies only as another does, excites nothing that
 * tells a dynamic system from a gain and an initial state: IB01AD would
 * take an order from singular values of rounding (1e-167 for a constant
 * set-point of 10 and speed of 5) and IB01BD return A = 0, C = 0. */
static int kiwi__subspace_check_excitation(const kiwi_subspace_experiment *ex,
                                           size_t count, size_t m, size_t total,
                                           double scale, const char *who,
                                           kiwi_error *err) {
  double mean[KIWI__MAX_SIGNALS] = {0}, sv[KIWI__MAX_SIGNALS];
  double superb[KIWI__MAX_SIGNALS];
  double *work = malloc(total * m * sizeof(double));
  if (work == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory", who);
  }
  for (size_t e = 0; e < count; ++e) {
    for (size_t k = 0; k < ex[e].samples; ++k) {
      for (size_t j = 0; j < m; ++j) {
        mean[j] += ex[e].u[k * m + j] / (double)total;
      }
    }
  }
  size_t row = 0;
  for (size_t e = 0; e < count; ++e) {
    for (size_t k = 0; k < ex[e].samples; ++k, ++row) {
      for (size_t j = 0; j < m; ++j) {
        work[row * m + j] = ex[e].u[k * m + j] - mean[j];
      }
    }
  }
  lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N',
                                   (lapack_int)total, (lapack_int)m, work,
                                   (lapack_int)m, sv, NULL, 1, NULL, 1, superb);
  free(work);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the SVD of the inputs failed (LAPACK %d)", who,
                      (int)info);
  }
  if (!(sv[m - 1] > KIWI__INPUT_RANK_TOL * scale)) {
    return kiwi__fail(
        err, KIWI_EARG,
        "%s: the data do not excite the system: %s (the inputs' "
        "deviations from their means have singular value %.3g, %.3g of the "
        "inputs' size %.3g); identify on runs where every input changes",
        who,
        m == 1 ? "the input is constant over all the samples"
               : "an input is constant, or changes only as others do",
        sv[m - 1], scale > 0.0 ? sv[m - 1] / scale : 0.0, scale);
  }
  return KIWI_OK;
}

/* The data checked: finite, and the inputs independent (the singular
 * values of all experiments' inputs stacked, by LAPACK); their largest
 * singular value into *scale. */
static int kiwi__subspace_check_data(const kiwi_subspace_experiment *ex,
                                     size_t count, size_t m, size_t p,
                                     size_t *total, double *scale,
                                     const char *who, kiwi_error *err) {
  *total = 0;
  for (size_t e = 0; e < count; ++e) {
    if (ex[e].samples == 0 || ex[e].y == NULL || ex[e].u == NULL) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: experiment %zu has no samples or a NULL u or y",
                        who, e + 1);
    }
    for (size_t k = 0; k < ex[e].samples; ++k) {
      for (size_t j = 0; j < m + p; ++j) {
        double v = j < m ? ex[e].u[k * m + j] : ex[e].y[k * p + (j - m)];
        if (!isfinite(v)) {
          return kiwi__fail(err, KIWI_EARG,
                            "%s: experiment %zu, sample %zu: %s%zu is not "
                            "finite",
                            who, e + 1, k + 1, j < m ? "u" : "y",
                            (j < m ? j : j - m) + 1);
        }
      }
    }
    *total += ex[e].samples;
  }
  double *stack = malloc(*total * m * sizeof(double));
  double *sv = malloc(m * sizeof(double)), *superb = malloc(m * sizeof(double));
  int status = KIWI_OK;
  if (stack == NULL || sv == NULL || superb == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory", who);
  } else {
    size_t row = 0;
    for (size_t e = 0; e < count; ++e) {
      memcpy(stack + row * m, ex[e].u, ex[e].samples * m * sizeof(double));
      row += ex[e].samples;
    }
    lapack_int info = LAPACKE_dgesvd(
        LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)*total, (lapack_int)m, stack,
        (lapack_int)m, sv, NULL, 1, NULL, 1, superb);
    if (info != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: the SVD of the inputs failed (LAPACK %d)", who,
                          (int)info);
    } else if (!(sv[m - 1] > KIWI__INPUT_RANK_TOL * sv[0])) {
      status = kiwi__fail(
          err, KIWI_EARG,
          "%s: the inputs are linearly dependent over the data (smallest "
          "singular value %.3g of largest %.3g): an input that is zero, or "
          "a copy or combination of others, cannot be told apart; identify "
          "with fewer inputs",
          who, sv[m - 1], sv[0]);
    }
  }
  if (status == KIWI_OK) {
    *scale = sv[0];
  }
  free(stack);
  free(sv);
  free(superb);
  return status;
}

/* Block rows: the given, or the default, within what the data allow
 * (each block >= 2 s samples, all together >= 2 (m + p + 1) s - 1). */
static int kiwi__subspace_block_rows(const kiwi_subspace_options *o,
                                     const kiwi_subspace_experiment *ex,
                                     size_t count, size_t m, size_t p,
                                     size_t total, size_t *s, const char *who,
                                     kiwi_error *err) {
  size_t shortest = ex[0].samples;
  for (size_t e = 1; e < count; ++e) {
    shortest = ex[e].samples < shortest ? ex[e].samples : shortest;
  }
  size_t most = (total + 1) / (2 * (m + p + 1));
  most = shortest / 2 < most ? shortest / 2 : most;
  most = most < KIWI__MAX_BLOCK_ROWS ? most : KIWI__MAX_BLOCK_ROWS;
  size_t want = o->block_rows;
  if (want == 0) {
    want = KIWI__DEFAULT_BLOCK_ROWS > o->order + 1 ? KIWI__DEFAULT_BLOCK_ROWS
                                                   : o->order + 1;
    want = want < most ? want : most;
  }
  if (o->block_rows == 0 && most < 2) { /* the data, not a given option */
    return kiwi__fail(err, KIWI_ESIZE,
                      "%s: %zu samples in all, the shortest experiment %zu: "
                      "too few for even 2 block rows (%zu samples per "
                      "experiment and %zu in all at least)",
                      who, total, shortest, (size_t)4, 4 * (m + p + 1) - 1);
  }
  if (want < 2 || want > most) {
    return kiwi__fail(err,
                      want < 2 && o->block_rows != 0 ? KIWI_EARG : KIWI_ESIZE,
                      "%s: block_rows %zu: needs 2 to %zu (%zu samples in "
                      "all, the shortest experiment %zu, at most %u)",
                      who, want, most, total, shortest, KIWI__MAX_BLOCK_ROWS);
  }
  if (o->order != 0 && (o->order >= want || o->order > p * want)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: order %zu: must be below block_rows %zu", who,
                      o->order, want);
  }
  *s = want;
  return KIWI_OK;
}

/* Workspace for both routines and every algorithm, from their documented
 * minima (SLICOT 5.0), generously rounded up. */
typedef struct kiwi__ib01_work {
  kiwi__fint nobr, m, l, ldr, ldwork, liwork;
  double *r, *dwork, *u, *y;
  kiwi__fint *iwork;
} kiwi__ib01_work;

static int kiwi__ib01_work_alloc(kiwi__ib01_work *w, size_t s, size_t m,
                                 size_t p, size_t longest) {
  size_t nr = 2 * (m + p) * s, n = p * s; /* the largest order */
  size_t ldr = nr > 3 * m * s ? nr : 3 * m * s;
  size_t ib01ad = (longest + 2) * nr + 4 * (s + 1) * (m + p) * s + 6 * nr +
                  2 * nr * (m + p + 1) + 1;
  size_t lnobr = p * s, mnobr = m * s, npl = n + p;
  size_t ib01bd = lnobr * n + (lnobr * n + 2 * n + (2 * m + p) * s + p) +
                  2 * lnobr * n + n * n + 8 * n + 4 * (mnobr + n) + 1 +
                  mnobr * npl * (m * npl + 1) + npl * npl + 4 * m * npl +
                  6 * mnobr + 3 * lnobr + p + m + 1;
  size_t ldwork = (ib01ad > ib01bd ? ib01ad : ib01bd) + 64;
  w->nobr = (kiwi__fint)s;
  w->m = (kiwi__fint)m;
  w->l = (kiwi__fint)p;
  w->ldr = (kiwi__fint)ldr;
  w->ldwork = (kiwi__fint)ldwork;
  w->liwork = (kiwi__fint)((m + p) * s + m * npl + n * n + n + 16);
  w->r = calloc(ldr * nr, sizeof(double));
  w->dwork = calloc(ldwork, sizeof(double));
  w->iwork = calloc((size_t)w->liwork, sizeof(kiwi__fint));
  w->u = calloc(longest * m, sizeof(double)); /* m >= 1 */
  w->y = calloc(longest * p, sizeof(double));
  return w->r && w->dwork && w->iwork && w->u && w->y && ldwork < INT32_MAX
             ? KIWI_OK
             : KIWI_ENOMEM;
}

static void kiwi__ib01_work_free(kiwi__ib01_work *w) {
  free(w->r);
  free(w->dwork);
  free(w->iwork);
  free(w->u);
  free(w->y);
}

/* IB01AD over all experiments with algorithm alg ('C' or 'Q'); SLICOT's
 * info and iwarn out, the estimated order into *n. Under the lock. */
static void kiwi__ib01ad_all(kiwi__ib01_work *w, char meth, char alg,
                             const kiwi_subspace_experiment *ex, size_t count,
                             double *sv, kiwi__fint *n, kiwi__fint *iwarn,
                             kiwi__fint *info) {
  const double rcond = 0.0, tol = -1.0; /* order: the largest log gap */
  char jobd = meth == 'M' ? 'M' : 'N', conct = 'N', ctrl = 'N';
  for (size_t e = 0; e < count; ++e) {
    char batch = count == 1 ? 'O' : e == 0 ? 'F' : e + 1 == count ? 'L' : 'I';
    kiwi__fint nsmp = (kiwi__fint)ex[e].samples;
    kiwi__to_colmajor(ex[e].y, ex[e].samples, (size_t)w->l, w->y,
                      ex[e].samples);
    kiwi__to_colmajor(ex[e].u, ex[e].samples, (size_t)w->m, w->u,
                      ex[e].samples);
    kiwi__fint ldu = nsmp;
    ib01ad_(&meth, &alg, &jobd, &batch, &conct, &ctrl, &w->nobr, &w->m, &w->l,
            &nsmp, w->u, &ldu, w->y, &nsmp, n, w->r, &w->ldr, sv, &rcond, &tol,
            w->iwork, w->dwork, &w->ldwork, iwarn, info, 1, 1, 1, 1, 1, 1);
    if (*info != 0) {
      return;
    }
  }
}

/* The model from IB01BD's matrices (column-major) into a kiwi_lti. */
static int kiwi__subspace_model(const kiwi__ib01_work *w, char meth, size_t n,
                                double ts, kiwi_lti **model, const char *who,
                                kiwi_error *err) {
  size_t m = (size_t)w->m, p = (size_t)w->l;
  kiwi__fint fn = (kiwi__fint)n, ldb = fn, ldd = w->l, one = 1, iwarn = 0,
             info = 0, nsmpl = 0, bwork[1] = {0};
  double *a = calloc(n * n + n * (m + 1) + p * n + p * (m + 1), sizeof(double));
  double *rm = malloc((n * n + n * m + p * n + p * m + 1) * sizeof(double));
  int status = KIWI_OK;
  if (a == NULL || rm == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory", who);
  } else {
    double *b = a + n * n, *c = b + n * (m + 1), *d = c + p * n, dum = 0.0;
    const double tol = 0.0;
    char job = 'A', jobck = 'N';
    ib01bd_(&meth, &job, &jobck, &w->nobr, &fn, &w->m, &w->l, &nsmpl, w->r,
            &w->ldr, a, &fn, c, &w->l, b, &ldb, d, &ldd, &dum, &one, &dum, &one,
            &dum, &one, &dum, &one, &tol, w->iwork, w->dwork, &w->ldwork, bwork,
            &iwarn, &info, 1, 1, 1);
    if (info != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: SLICOT IB01BD failed (info %d) for order %zu",
                          who, (int)info, n);
    } else {
      double *ra = rm, *rb = ra + n * n, *rc = rb + n * m, *rd = rc + p * n;
      kiwi__transpose(a, n, n, ra); /* column-major n x n -> row-major */
      kiwi__transpose(b, m, n, rb); /* n x m */
      kiwi__transpose(c, n, p, rc); /* p x n */
      kiwi__transpose(d, m, p, rd); /* p x m */
      status = kiwi_lti_create(model, n, m, p, ts, ra, rb, rc, rd, err);
    }
  }
  free(a);
  free(rm);
  return status;
}

/* The scalar arguments of kiwi_subspace_identify: the report's and the
 * options' versions (the options into *o), the sizes, ts and the method. */
static int kiwi__subspace_check_args(const kiwi_subspace_options *options,
                                     const kiwi_subspace_report *report,
                                     size_t count, size_t m, size_t p,
                                     double ts, kiwi_subspace_options *o,
                                     const char *who, kiwi_error *err) {
  int status =
      kiwi__check_version(report->version, KIWI_SUBSPACE_REPORT_VERSION,
                          "kiwi_subspace_report", who, err);
  if (status == KIWI_OK && options != NULL) {
    status =
        kiwi__check_version(options->version, KIWI_SUBSPACE_OPTIONS_VERSION,
                            "kiwi_subspace_options", who, err);
    *o = *options;
  }
  if (status != KIWI_OK) {
    return status;
  }
  if (count == 0 || count > KIWI__MAX_EXPERIMENTS) {
    return kiwi__fail(err, KIWI_EARG, "%s: count %zu: 1 to %u experiments", who,
                      count, KIWI__MAX_EXPERIMENTS);
  }
  if (m == 0 || p == 0 || m > KIWI__MAX_SIGNALS || p > KIWI__MAX_SIGNALS) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: m %zu, p %zu: 1 to %u inputs and outputs", who, m, p,
                      KIWI__MAX_SIGNALS);
  }
  if (!(ts >= KIWI_LTI_MIN_TS) || !isfinite(ts)) {
    return kiwi__fail(err, KIWI_EARG, "%s: ts %g: a sampling time > 0 s", who,
                      ts);
  }
  if (o->method != KIWI_SUBSPACE_N4SID && o->method != KIWI_SUBSPACE_MOESP) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: method %d: KIWI_SUBSPACE_N4SID or "
                      "KIWI_SUBSPACE_MOESP",
                      who, o->method);
  }
  return KIWI_OK;
}

/* IB01AD on every experiment (the Cholesky route, QR when the correlation
 * is not definite), then the model of the order asked for or suggested,
 * under the lock that SLICOT's IB01 routines need. The singular values go
 * to sv (p s), the suggested order to *suggested, whether QR was used to
 * *fallback, the order used to *order. */
static int kiwi__subspace_solve(kiwi__ib01_work *w,
                                const kiwi_subspace_options *o,
                                const kiwi_subspace_experiment *experiments,
                                size_t count, size_t s, double ts, double *sv,
                                size_t *suggested, int *fallback, size_t *order,
                                kiwi_lti **model, const char *who,
                                kiwi_error *err) {
  char meth = o->method == KIWI_SUBSPACE_MOESP ? 'M' : 'N';
  kiwi__fint n = 0, iwarn = 0, info = 0;
  int status = KIWI_OK;
  pthread_mutex_lock(&kiwi__ib01_lock);
  kiwi__ib01ad_all(w, meth, 'C', experiments, count, sv, &n, &iwarn, &info);
  *fallback = iwarn == 2; /* one block: IB01AD went on by QR itself */
  if (info == 1) {        /* blocks: the correlation was not definite */
    *fallback = 1;
    memset(w->r, 0,
           (size_t)w->ldr * 2 * (size_t)(w->m + w->l) * (size_t)w->nobr *
               sizeof(double));
    kiwi__ib01ad_all(w, meth, 'Q', experiments, count, sv, &n, &iwarn, &info);
  }
  if (info != 0) {
    status = kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: SLICOT IB01AD failed (info %d)", who, (int)info);
  } else if (iwarn == 3 || n <= 0) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: every singular value is zero: the data are "
                        "identically zero",
                        who);
  }
  *suggested = n > 0 ? (size_t)n : 0;
  *order = o->order != 0 ? o->order : *suggested;
  if (status == KIWI_OK && *order >= s) {
    status = kiwi__fail(err, KIWI_ESIZE,
                        "%s: the singular values suggest order %zu, which "
                        "needs block_rows above it (now %zu)",
                        who, *order, s);
  }
  if (status == KIWI_OK) {
    status = kiwi__subspace_model(w, meth, *order, ts, model, who, err);
  }
  pthread_mutex_unlock(&kiwi__ib01_lock);
  return status;
}

int kiwi_subspace_identify(kiwi_lti **model,
                           const kiwi_subspace_experiment *experiments,
                           size_t count, size_t m, size_t p, double ts,
                           const kiwi_subspace_options *options,
                           double *singular_values, size_t capacity,
                           kiwi_subspace_report *report, kiwi_error *err) {
  const char *who = "kiwi_subspace_identify";
  KIWI__BEGIN_CREATE(model, who, err);
  KIWI__REQUIRE(experiments, who, err);
  KIWI__REQUIRE(report, who, err);
  int slicot = kiwi__slicot_required("IB01AD", who, err);
  if (slicot != KIWI_OK) {
    return slicot;
  }
  kiwi_subspace_options o = KIWI_SUBSPACE_OPTIONS_INIT;
  int status =
      kiwi__subspace_check_args(options, report, count, m, p, ts, &o, who, err);
  size_t total = 0, s = 0;
  double scale = 0.0;
  if (status == KIWI_OK) {
    status = kiwi__subspace_check_data(experiments, count, m, p, &total, &scale,
                                       who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__subspace_block_rows(&o, experiments, count, m, p, total, &s,
                                       who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__subspace_check_excitation(experiments, count, m, total,
                                             scale, who, err);
  }
  if (status == KIWI_OK && singular_values != NULL && capacity < p * s) {
    status = kiwi__fail(err, KIWI_ESIZE,
                        "%s: capacity %zu: the singular values need %zu", who,
                        capacity, p * s);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t longest = 0;
  for (size_t e = 0; e < count; ++e) {
    longest =
        experiments[e].samples > longest ? experiments[e].samples : longest;
  }
  kiwi__ib01_work w;
  memset(&w, 0, sizeof w);
  double *sv = malloc(p * s * sizeof(double));
  if (kiwi__ib01_work_alloc(&w, s, m, p, longest) != KIWI_OK || sv == NULL) {
    kiwi__ib01_work_free(&w);
    free(sv);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory (block_rows %zu)",
                      who, s);
  }
  size_t order = 0, suggested = 0;
  int fallback = 0;
  status = kiwi__subspace_solve(&w, &o, experiments, count, s, ts, sv,
                                &suggested, &fallback, &order, model, who, err);
  if (status == KIWI_OK) {
    report->order = order;
    report->suggested_order = suggested;
    report->block_rows = s;
    report->samples = total;
    report->singular_value_count = p * s;
    report->qr_fallback = fallback;
    for (size_t k = 0; k < KIWI_SUBSPACE_REPORT_SV; ++k) {
      report->leading_singular_values[k] = k < p * s ? sv[k] : 0.0;
    }
    if (singular_values != NULL) {
      memcpy(singular_values, sv, p * s * sizeof(double));
    }
  }
  kiwi__ib01_work_free(&w);
  free(sv);
  return status;
}
