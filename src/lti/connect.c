/*
 * Series, parallel, append and feedback of LTI systems (kiwi/connect.h):
 * the block matrices of each interconnection, written out, and the names
 * carried over.
 */
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/connect.h"

/* The sampling time of a pair: equal, or one a static gain of ts 0. */
static int kiwi__pair_ts(const kiwi_lti *a, const kiwi_lti *b, double *ts,
                         const char *who, kiwi_error *err) {
  double ta = kiwi_lti_ts(a), tb = kiwi_lti_ts(b);
  int a_static = kiwi_lti_state_count(a) == 0 && ta == 0.0;
  int b_static = kiwi_lti_state_count(b) == 0 && tb == 0.0;
  if (ta == tb || a_static || b_static) {
    *ts = a_static ? tb : ta;
    return KIWI_OK;
  }
  return kiwi__fail(err, KIWI_EARG,
                    "%s: sampling times differ (%g s and %g s): sample both "
                    "at one",
                    who, ta, tb);
}

/* dst's signal (kind, at) named as src's (kind_src, from). */
static int kiwi__copy_name(kiwi_lti *dst, kiwi_lti_signal kind, size_t at,
                           const kiwi_lti *src, kiwi_lti_signal kind_src,
                           size_t from, kiwi_error *err) {
  return kiwi_lti_set_name(dst, kind, at, kiwi_lti_name(src, kind_src, from),
                           kiwi_lti_unit(src, kind_src, from), err);
}

/* The states of a then b; inputs and outputs named by the systems given
 * (NULL: default names) with an offset for the second. */
static int kiwi__name_parts(kiwi_lti *sys, const kiwi_lti *a, const kiwi_lti *b,
                            const kiwi_lti *in_a, const kiwi_lti *in_b,
                            const kiwi_lti *out_a, const kiwi_lti *out_b,
                            kiwi_error *err) {
  int status = KIWI_OK;
  size_t na = kiwi_lti_state_count(a);
  for (size_t i = 0; status == KIWI_OK && i < na; ++i) {
    status = kiwi__copy_name(sys, KIWI_LTI_STATE, i, a, KIWI_LTI_STATE, i, err);
  }
  for (size_t i = 0; status == KIWI_OK && i < kiwi_lti_state_count(b); ++i) {
    status =
        kiwi__copy_name(sys, KIWI_LTI_STATE, na + i, b, KIWI_LTI_STATE, i, err);
  }
  const kiwi_lti *ins[2] = {in_a, in_b}, *outs[2] = {out_a, out_b};
  size_t at_in = 0, at_out = 0;
  for (int k = 0; k < 2; ++k) {
    for (size_t i = 0; status == KIWI_OK && ins[k] != NULL &&
                       i < kiwi_lti_input_count(ins[k]);
         ++i) {
      status = kiwi__copy_name(sys, KIWI_LTI_INPUT, at_in + i, ins[k],
                               KIWI_LTI_INPUT, i, err);
    }
    at_in += ins[k] != NULL ? kiwi_lti_input_count(ins[k]) : 0;
    for (size_t i = 0; status == KIWI_OK && outs[k] != NULL &&
                       i < kiwi_lti_output_count(outs[k]);
         ++i) {
      status = kiwi__copy_name(sys, KIWI_LTI_OUTPUT, at_out + i, outs[k],
                               KIWI_LTI_OUTPUT, i, err);
    }
    at_out += outs[k] != NULL ? kiwi_lti_output_count(outs[k]) : 0;
  }
  return status;
}

/* The four blocks of a new system, zeroed, in one allocation. */
typedef struct kiwi__blocks {
  size_t n, m, p;
  double *A, *B, *C, *D;
} kiwi__blocks;

static int kiwi__blocks_new(kiwi__blocks *k, size_t n, size_t m, size_t p,
                            const char *who, kiwi_error *err) {
  k->n = n;
  k->m = m;
  k->p = p;
  k->A = calloc(n * n + n * m + p * n + p * m + 1, sizeof(double));
  if (k->A == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu states", who,
                      n);
  }
  k->B = k->A + n * n;
  k->C = k->B + n * m;
  k->D = k->C + p * n;
  return KIWI_OK;
}

/* dst (rows x cols block at (r0, c0) of a matrix with `ld` columns) +=
 * src (rows x cols) */
static void kiwi__put(double *dst, size_t ld, size_t r0, size_t c0,
                      const double *src, size_t rows, size_t cols) {
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) {
      dst[(r0 + i) * ld + c0 + j] += src[i * cols + j];
    }
  }
}

/* dst block += X Z (X rows x k, Z k x cols) */
static void kiwi__put_product(double *dst, size_t ld, size_t r0, size_t c0,
                              const double *X, const double *Z, size_t rows,
                              size_t k, size_t cols) {
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) {
      double sum = 0.0;
      for (size_t l = 0; l < k; ++l) {
        sum += X[i * k + l] * Z[l * cols + j];
      }
      dst[(r0 + i) * ld + c0 + j] += sum;
    }
  }
}

/* The system of the blocks into *made; the blocks are freed. */
static int kiwi__blocks_finish(kiwi__blocks *k, double ts, kiwi_lti **made,
                               kiwi_error *err) {
  int status =
      kiwi_lti_create(made, k->n, k->m, k->p, ts, k->A, k->B, k->C, k->D, err);
  free(k->A);
  k->A = NULL;
  return status;
}

#define KIWI__DATA(sys, which) kiwi_lti_data((sys), KIWI_LTI_##which)

int kiwi_lti_series(kiwi_lti **out, const kiwi_lti *first,
                    const kiwi_lti *second, kiwi_error *err) {
  const char *who = "kiwi_lti_series";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(first, who, err);
  KIWI__REQUIRE(second, who, err);
  size_t n1 = kiwi_lti_state_count(first), n2 = kiwi_lti_state_count(second);
  size_t m = kiwi_lti_input_count(first), p1 = kiwi_lti_output_count(first);
  size_t p = kiwi_lti_output_count(second);
  if (p1 != kiwi_lti_input_count(second)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the first system has %zu outputs, the second %zu "
                      "inputs",
                      who, p1, kiwi_lti_input_count(second));
  }
  double ts = 0.0;
  int status = kiwi__pair_ts(first, second, &ts, who, err);
  kiwi__blocks k = {0, 0, 0, NULL, NULL, NULL, NULL};
  if (status == KIWI_OK) {
    status = kiwi__blocks_new(&k, n1 + n2, m, p, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = n1 + n2;
  /* A = [A1 0; B2 C1 A2], B = [B1; B2 D1], C = [D2 C1  C2], D = D2 D1 */
  kiwi__put(k.A, n, 0, 0, KIWI__DATA(first, A), n1, n1);
  kiwi__put_product(k.A, n, n1, 0, KIWI__DATA(second, B), KIWI__DATA(first, C),
                    n2, p1, n1);
  kiwi__put(k.A, n, n1, n1, KIWI__DATA(second, A), n2, n2);
  kiwi__put(k.B, m, 0, 0, KIWI__DATA(first, B), n1, m);
  kiwi__put_product(k.B, m, n1, 0, KIWI__DATA(second, B), KIWI__DATA(first, D),
                    n2, p1, m);
  kiwi__put_product(k.C, n, 0, 0, KIWI__DATA(second, D), KIWI__DATA(first, C),
                    p, p1, n1);
  kiwi__put(k.C, n, 0, n1, KIWI__DATA(second, C), p, n2);
  kiwi__put_product(k.D, m, 0, 0, KIWI__DATA(second, D), KIWI__DATA(first, D),
                    p, p1, m);
  kiwi_lti *made = NULL;
  status = kiwi__blocks_finish(&k, ts, &made, err);
  if (status == KIWI_OK) {
    status =
        kiwi__name_parts(made, first, second, first, NULL, second, NULL, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(made);
    return status;
  }
  *out = made;
  return KIWI_OK;
}

/* parallel (sum = 1) or append (sum = 0) */
static int kiwi__side_by_side(kiwi_lti **out, const kiwi_lti *first,
                              const kiwi_lti *second, int sum, const char *who,
                              kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(first, who, err);
  KIWI__REQUIRE(second, who, err);
  size_t n1 = kiwi_lti_state_count(first), n2 = kiwi_lti_state_count(second);
  size_t m1 = kiwi_lti_input_count(first), m2 = kiwi_lti_input_count(second);
  size_t p1 = kiwi_lti_output_count(first), p2 = kiwi_lti_output_count(second);
  if (sum && (m1 != m2 || p1 != p2)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: %zu x %zu and %zu x %zu systems: parallel ones "
                      "need the same inputs and outputs",
                      who, p1, m1, p2, m2);
  }
  double ts = 0.0;
  int status = kiwi__pair_ts(first, second, &ts, who, err);
  size_t n = n1 + n2, m = sum ? m1 : m1 + m2, p = sum ? p1 : p1 + p2;
  kiwi__blocks k = {0, 0, 0, NULL, NULL, NULL, NULL};
  if (status == KIWI_OK) {
    status = kiwi__blocks_new(&k, n, m, p, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t c2 = sum ? 0 : m1, r2 = sum ? 0 : p1;
  kiwi__put(k.A, n, 0, 0, KIWI__DATA(first, A), n1, n1);
  kiwi__put(k.A, n, n1, n1, KIWI__DATA(second, A), n2, n2);
  kiwi__put(k.B, m, 0, 0, KIWI__DATA(first, B), n1, m1);
  kiwi__put(k.B, m, n1, c2, KIWI__DATA(second, B), n2, m2);
  kiwi__put(k.C, n, 0, 0, KIWI__DATA(first, C), p1, n1);
  kiwi__put(k.C, n, r2, n1, KIWI__DATA(second, C), p2, n2);
  kiwi__put(k.D, m, 0, 0, KIWI__DATA(first, D), p1, m1);
  kiwi__put(k.D, m, r2, c2, KIWI__DATA(second, D), p2, m2);
  kiwi_lti *made = NULL;
  status = kiwi__blocks_finish(&k, ts, &made, err);
  if (status == KIWI_OK) {
    status = kiwi__name_parts(made, first, second, first, sum ? NULL : second,
                              first, sum ? NULL : second, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(made);
    return status;
  }
  *out = made;
  return KIWI_OK;
}

int kiwi_lti_parallel(kiwi_lti **out, const kiwi_lti *first,
                      const kiwi_lti *second, kiwi_error *err) {
  return kiwi__side_by_side(out, first, second, 1, "kiwi_lti_parallel", err);
}

int kiwi_lti_append(kiwi_lti **out, const kiwi_lti *first,
                    const kiwi_lti *second, kiwi_error *err) {
  return kiwi__side_by_side(out, first, second, 0, "kiwi_lti_append", err);
}

/* KIWI_EARG unless the `count` indices are below `limit` and distinct. */
static int kiwi__check_indices(const size_t *index, size_t count, size_t limit,
                               const char *what, const char *who,
                               kiwi_error *err) {
  for (size_t k = 0; k < count; ++k) {
    if (index[k] >= limit) {
      return kiwi__fail(err, KIWI_EARG, "%s: %s[%zu] = %zu of %zu", who, what,
                        k, index[k], limit);
    }
    for (size_t l = 0; l < k; ++l) {
      if (index[l] == index[k]) {
        return kiwi__fail(err, KIWI_EARG, "%s: %s[%zu] repeats %zu", who, what,
                          k, index[k]);
      }
    }
  }
  return KIWI_OK;
}

/* The arguments of kiwi_lti_feedback: the sign, the index lists, the
 * feedback system's shape and the common sampling time (into *ts). */
static int kiwi__feedback_check(const kiwi_lti *plant, const kiwi_lti *feedback,
                                int sign, const size_t *inputs, size_t r,
                                const size_t *outputs, size_t q, double *ts,
                                const char *who, kiwi_error *err) {
  if (sign != -1 && sign != 1) {
    return kiwi__fail(err, KIWI_EARG, "%s: sign = %d: -1 or +1", who, sign);
  }
  size_t m = kiwi_lti_input_count(plant), p = kiwi_lti_output_count(plant);
  if ((inputs == NULL) != (r == 0) || (outputs == NULL) != (q == 0)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: an index list and its length disagree (NULL with "
                      "0 means all)",
                      who);
  }
  size_t nr = r > 0 ? r : m, nq = q > 0 ? q : p;
  int status = kiwi__check_indices(inputs, r, m, "inputs", who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_indices(outputs, q, p, "outputs", who, err);
  }
  if (status == KIWI_OK && (kiwi_lti_input_count(feedback) != nq ||
                            kiwi_lti_output_count(feedback) != nr)) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: the feedback system is %zu x %zu; closing %zu "
                        "outputs onto %zu inputs needs %zu x %zu",
                        who, kiwi_lti_output_count(feedback),
                        kiwi_lti_input_count(feedback), nq, nr, nr, nq);
  }
  if (status == KIWI_OK) {
    status = kiwi__pair_ts(plant, feedback, ts, who, err);
  }
  return status;
}

/* The loop's signals as the plant's inputs: with F = s Su' D2 Sy (m x p)
 * and E = I - F D1 (m x m), G = E^-1 [F C1 | s Su' C2 | I] (m x wide,
 * wide = n1 + n2 + m) gives u = G [x1; x2; v]. F (m x p), E (m x m) and G
 * are caller workspace, zeroed. KIWI_ESINGULAR for a singular E. */
static int kiwi__feedback_inputs(const kiwi_lti *plant,
                                 const kiwi_lti *feedback, int sign,
                                 const size_t *inputs, size_t nr, size_t r,
                                 const size_t *outputs, size_t nq, size_t q,
                                 double *F, double *E, double *G,
                                 const char *who, kiwi_error *err) {
  size_t n1 = kiwi_lti_state_count(plant), m = kiwi_lti_input_count(plant),
         p = kiwi_lti_output_count(plant);
  size_t n2 = kiwi_lti_state_count(feedback), n = n1 + n2, wide = n + m;
  const double *C1 = KIWI__DATA(plant, C), *D1 = KIWI__DATA(plant, D);
  const double *C2 = KIWI__DATA(feedback, C), *D2 = KIWI__DATA(feedback, D);
  for (size_t a = 0; a < nr; ++a) {
    size_t row = r > 0 ? inputs[a] : a;
    for (size_t b = 0; b < nq; ++b) {
      size_t col = q > 0 ? outputs[b] : b;
      F[row * p + col] += sign * D2[a * nq + b];
    }
  }
  for (size_t i = 0; i < m; ++i) {
    for (size_t j = 0; j < m; ++j) {
      double sum = i == j ? 1.0 : 0.0;
      for (size_t l = 0; l < p; ++l) {
        sum -= F[i * p + l] * D1[l * m + j];
      }
      E[i * m + j] = sum;
    }
    G[i * wide + n + i] = 1.0;
  }
  kiwi__put_product(G, wide, 0, 0, F, C1, m, p, n1);
  for (size_t a = 0; a < nr; ++a) {
    size_t row = r > 0 ? inputs[a] : a;
    for (size_t j = 0; j < n2; ++j) {
      G[row * wide + n1 + j] += sign * C2[a * n2 + j];
    }
  }
  lapack_int *piv = malloc((m + 1) * sizeof(lapack_int));
  if (piv == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  lapack_int info =
      LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)m, (lapack_int)wide, E,
                    (lapack_int)m, piv, G, (lapack_int)wide);
  free(piv);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ESINGULAR,
                      "%s: the algebraic loop I - sign D_plant D_feedback is "
                      "singular",
                      who);
  }
  return KIWI_OK;
}

/* The closed loop's matrices into k from G (kiwi__feedback_inputs): Y =
 * [C1 0 | 0] + D1 G (p x wide) gives y; x1' = A1 x1 + B1 G [.] and x2' =
 * A2 x2 + B2 Sy Y [.]. Y, B1G (n1 x wide), SyY (nq x wide) and B2Y (n2 x
 * wide) are caller workspace. */
static void kiwi__feedback_assemble(const kiwi_lti *plant,
                                    const kiwi_lti *feedback,
                                    const size_t *outputs, size_t nq, size_t q,
                                    const double *G, double *Y, double *B1G,
                                    double *SyY, double *B2Y, kiwi__blocks *k) {
  size_t n1 = kiwi_lti_state_count(plant), m = kiwi_lti_input_count(plant),
         p = kiwi_lti_output_count(plant);
  size_t n2 = kiwi_lti_state_count(feedback), n = n1 + n2, wide = n + m;
  kiwi__put(Y, wide, 0, 0, KIWI__DATA(plant, C), p, n1);
  kiwi__put_product(Y, wide, 0, 0, KIWI__DATA(plant, D), G, p, m, wide);
  kiwi__put_product(B1G, wide, 0, 0, KIWI__DATA(plant, B), G, n1, m, wide);
  for (size_t b = 0; b < nq; ++b) {
    size_t row = q > 0 ? outputs[b] : b;
    memcpy(SyY + b * wide, Y + row * wide, wide * sizeof(double));
  }
  kiwi__put_product(B2Y, wide, 0, 0, KIWI__DATA(feedback, B), SyY, n2, nq,
                    wide);
  kiwi__put(k->A, n, 0, 0, KIWI__DATA(plant, A), n1, n1);
  kiwi__put(k->A, n, n1, n1, KIWI__DATA(feedback, A), n2, n2);
  for (size_t i = 0; i < n; ++i) {
    const double *row = i < n1 ? B1G + i * wide : B2Y + (i - n1) * wide;
    for (size_t j = 0; j < n; ++j) {
      k->A[i * n + j] += row[j];
    }
    memcpy(k->B + i * m, row + n, m * sizeof(double));
  }
  for (size_t i = 0; i < p; ++i) {
    memcpy(k->C + i * n, Y + i * wide, n * sizeof(double));
    memcpy(k->D + i * m, Y + i * wide + n, m * sizeof(double));
  }
}

int kiwi_lti_feedback(kiwi_lti **out, const kiwi_lti *plant,
                      const kiwi_lti *feedback, int sign, const size_t *inputs,
                      size_t r, const size_t *outputs, size_t q,
                      kiwi_error *err) {
  const char *who = "kiwi_lti_feedback";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(plant, who, err);
  KIWI__REQUIRE(feedback, who, err);
  double ts = 0.0;
  int status = kiwi__feedback_check(plant, feedback, sign, inputs, r, outputs,
                                    q, &ts, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n1 = kiwi_lti_state_count(plant), m = kiwi_lti_input_count(plant),
         p = kiwi_lti_output_count(plant);
  size_t n2 = kiwi_lti_state_count(feedback);
  size_t nr = r > 0 ? r : m, nq = q > 0 ? q : p;
  size_t n = n1 + n2, wide = n + m; /* the columns [x1 x2 | v] */
  size_t doubles = m * p + m * m + m * wide + p * wide + n1 * wide + nq * wide +
                   n2 * wide + 1;
  double *F = calloc(doubles, sizeof(double));
  kiwi__blocks k = {0, 0, 0, NULL, NULL, NULL, NULL};
  if (F == NULL || kiwi__blocks_new(&k, n, m, p, who, err) != KIWI_OK) {
    free(F);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *E = F + m * p, *G = E + m * m, *Y = G + m * wide;
  double *B1G = Y + p * wide, *SyY = B1G + n1 * wide, *B2Y = SyY + nq * wide;
  status = kiwi__feedback_inputs(plant, feedback, sign, inputs, nr, r, outputs,
                                 nq, q, F, E, G, who, err);
  if (status != KIWI_OK) {
    free(F);
    free(k.A);
    return status;
  }
  kiwi__feedback_assemble(plant, feedback, outputs, nq, q, G, Y, B1G, SyY, B2Y,
                          &k);
  free(F);
  kiwi_lti *made = NULL;
  status = kiwi__blocks_finish(&k, ts, &made, err);
  if (status == KIWI_OK) {
    status =
        kiwi__name_parts(made, plant, feedback, plant, NULL, plant, NULL, err);
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(made);
    return status;
  }
  *out = made;
  return KIWI_OK;
}
