/*
 * Matrix exponential by scaling and squaring (Higham 2005), on block upper
 * triangular matrices [A E; 0 N] held as their three blocks. Products of
 * such matrices stay in the form:
 *     [A1 E1; 0 N1] [A2 E2; 0 N2] = [A1 A2, A1 E2 + E1 N2; 0, N1 N2].
 * The Pade denominator is solved with LAPACK dgesv (see kiwi__pade_solve).
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "numeric/expm.h"
#include "base/clones.h"
#include "numeric/slicot.h"

/* the products below get AVX2 clones (clones.h) */

/* A block upper triangular matrix [A E; 0 C]: `a` is its top block row
 * [A E], n x (n + r) row-major (A(i, j) at a[i (n + r) + j], E(i, j) at
 * a[i (n + r) + n + j]); `c` is C, r x r. One allocation owned elsewhere. */
typedef struct kiwi__tri {
  double *a, *c;
} kiwi__tri;

typedef struct kiwi__expm_work {
  size_t n, r;
  kiwi__tri m, m2, m4, m6, u, v, tmp, tmp2;
  double *block;
} kiwi__expm_work;

static size_t kiwi__tri_size(size_t n, size_t r) {
  return n * n + n * r + r * r;
}

static void kiwi__tri_bind(kiwi__tri *t, double *at, size_t n, size_t r) {
  t->a = at;
  t->c = at + n * (n + r);
}

#if defined(__GNUC__)
typedef double kiwi__v4 __attribute__((vector_size(32)));
#define KIWI__ROWS_IN_REGISTERS 1
#else
#define KIWI__ROWS_IN_REGISTERS 0
#endif

#if KIWI__ROWS_IN_REGISTERS
/* Row i of z_top's first 4 * blocks entries (w = 4 * blocks, so the whole
 * row) summed in registers, in the order of the loop below: the k of the
 * A part one after another, skipping zeros. */
static inline __attribute__((always_inline)) void
kiwi__row_in_registers(const double *restrict xi, const double *restrict ya,
                       double *restrict zi, size_t n, size_t blocks) {
  size_t w = 4 * blocks;
  kiwi__v4 a0 = {0.0, 0.0, 0.0, 0.0}, a1 = a0, a2 = a0, a3 = a0;
  for (size_t k = 0; k < n; ++k) {
    double xik = xi[k];
    if (xik == 0.0) {
      continue;
    }
    const double *yk = ya + k * w;
    kiwi__v4 c;
    memcpy(&c, yk, sizeof c);
    a0 += xik * c;
    if (blocks > 1) {
      memcpy(&c, yk + 4, sizeof c);
      a1 += xik * c;
    }
    if (blocks > 2) {
      memcpy(&c, yk + 8, sizeof c);
      a2 += xik * c;
    }
    if (blocks > 3) {
      memcpy(&c, yk + 12, sizeof c);
      a3 += xik * c;
    }
  }
  memcpy(zi, &a0, sizeof a0);
  if (blocks > 1) {
    memcpy(zi + 4, &a1, sizeof a1);
  }
  if (blocks > 2) {
    memcpy(zi + 8, &a2, sizeof a2);
  }
  if (blocks > 3) {
    memcpy(zi + 12, &a3, sizeof a3);
  }
}
#endif

/*
 * z = x y (z distinct from x and y). The top block row [A E] of each
 * operand is one n x (n + r) row-major array (see kiwi__tri_bind), so
 * z_top(i, :) = sum_k x_a(i, k) y_top(k, :) + sum_k x_e(i, k) [0 y_c](k, :)
 * runs along contiguous rows of n + r entries, which vectorise. A row of
 * at most 16 entries, a multiple of 4 (the zero-order hold of the Kiwi
 * model: 12), is summed in registers, in the same order.
 */
KIWI__CLONES
static void kiwi__tri_mul(const kiwi__tri *x, const kiwi__tri *y, kiwi__tri *z,
                          size_t n, size_t r) {
  size_t w = n + r; /* the top block row's width */
  /* a zero y_c (the powers of [A B; 0 0]) adds nothing through x_e */
  int c_zero = 1;
  for (size_t k = 0; k < r * r; ++k) {
    c_zero &= y->c[k] == 0.0;
  }
  for (size_t i = 0; i < n; ++i) {
    double *restrict zi = z->a + i * w;
    const double *xi = x->a + i * w;
    switch (KIWI__ROWS_IN_REGISTERS && w % 4 == 0 && w <= 16 ? w / 4 : 0) {
#if KIWI__ROWS_IN_REGISTERS
    case 1:
      kiwi__row_in_registers(xi, y->a, zi, n, 1);
      break;
    case 2:
      kiwi__row_in_registers(xi, y->a, zi, n, 2);
      break;
    case 3:
      kiwi__row_in_registers(xi, y->a, zi, n, 3);
      break;
    case 4:
      kiwi__row_in_registers(xi, y->a, zi, n, 4);
      break;
#endif
    default:
      for (size_t j = 0; j < w; ++j) {
        zi[j] = 0.0;
      }
      for (size_t k = 0; k < n; ++k) { /* x_a(i, k) times row k of y_top */
        double xik = xi[k];
        if (xik == 0.0) {
          continue;
        }
        const double *restrict yk = y->a + k * w;
        for (size_t j = 0; j < w; ++j) {
          zi[j] += xik * yk[j];
        }
      }
      break;
    }
    for (size_t k = 0; !c_zero && k < r; ++k) { /* + x_e(i, k) row k of y_c */
      double xik = xi[n + k];
      if (xik == 0.0) {
        continue;
      }
      const double *restrict yk = y->c + k * r;
      for (size_t j = 0; j < r; ++j) {
        zi[n + j] += xik * yk[j];
      }
    }
  }
  for (size_t i = 0; i < r; ++i) {
    for (size_t j = 0; j < r; ++j) {
      double sum = 0.0;
      for (size_t k = 0; k < r; ++k) {
        sum += x->c[i * r + k] * y->c[k * r + j];
      }
      z->c[i * r + j] = sum;
    }
  }
}

/* z = sum_k coef[k] x_k over the given matrices, plus diag * I */
KIWI__CLONES
static void kiwi__tri_combine(kiwi__tri *z, size_t n, size_t r, double diag,
                              size_t count, const double *coef,
                              const kiwi__tri *const *x) {
  size_t sizes[2] = {n * (n + r), r * r};
  for (int part = 0; part < 2; ++part) {
    double *restrict out = part == 0 ? z->a : z->c;
    for (size_t idx = 0; idx < sizes[part]; ++idx) {
      out[idx] = 0.0;
    }
    for (size_t k = 0; k < count; ++k) { /* out += coef[k] x_k: axpy form */
      const double *restrict in = part == 0 ? x[k]->a : x[k]->c;
      double ck = coef[k];
      for (size_t idx = 0; idx < sizes[part]; ++idx) {
        out[idx] += ck * in[idx];
      }
    }
  }
  for (size_t i = 0; i < n; ++i) {
    z->a[i * (n + r) + i] += diag;
  }
  for (size_t i = 0; i < r; ++i) {
    z->c[i * r + i] += diag;
  }
}

static double kiwi__tri_norm1(const kiwi__tri *t, size_t n, size_t r) {
  double best = 0.0;
  size_t w = n + r;
  for (size_t j = 0; j < n; ++j) { /* columns of [A; 0] */
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      sum += fabs(t->a[i * w + j]);
    }
    best = fmax(best, sum);
  }
  for (size_t j = 0; j < r; ++j) { /* columns of [E; N] */
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      sum += fabs(t->a[i * w + n + j]);
    }
    for (size_t i = 0; i < r; ++i) {
      sum += fabs(t->c[i * r + j]);
    }
    best = fmax(best, sum);
  }
  return best;
}

/* Pade coefficients b_0..b_m of degree m (Higham 2005, eq. 2.3) */
static const double kiwi__b3[] = {120.0, 60.0, 12.0, 1.0};
static const double kiwi__b5[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
static const double kiwi__b7[] = {17297280.0, 8648640.0, 1995840.0, 277200.0,
                                  25200.0,    1512.0,    56.0,      1.0};
static const double kiwi__b9[] = {
    17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
    2162160.0,     110880.0,     3960.0,       90.0,        1.0};
static const double kiwi__b13[] = {64764752532480000.0,
                                   32382376266240000.0,
                                   7771770303897600.0,
                                   1187353796428800.0,
                                   129060195264000.0,
                                   10559470521600.0,
                                   670442572800.0,
                                   33522128640.0,
                                   1323241920.0,
                                   40840800.0,
                                   960960.0,
                                   16380.0,
                                   182.0,
                                   1.0};
/* theta_m: the largest 1-norm for which degree m is accurate to eps */
static const double kiwi__theta[5] = {
    1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1,
    2.097847961257068e0, 5.371920351148152e0};

/* U and V of the Pade approximant of degree m <= 9 (powers up to m - 1) */
static void kiwi__pade_low(kiwi__expm_work *w, int m) {
  size_t n = w->n, r = w->r;
  const double *b = m == 3   ? kiwi__b3
                    : m == 5 ? kiwi__b5
                    : m == 7 ? kiwi__b7
                             : kiwi__b9;
  const kiwi__tri *powers[4] = {&w->m2, &w->m4, &w->m6, &w->tmp2};
  int terms = (m - 1) / 2; /* even powers M^2 .. M^(m-1) */
  double odd[4], even[4];
  for (int k = 0; k < terms; ++k) {
    odd[k] = b[2 * k + 3];
    even[k] = b[2 * k + 2];
  }
  kiwi__tri_combine(&w->tmp, n, r, b[1], (size_t)terms, odd, powers);
  kiwi__tri_mul(&w->m, &w->tmp, &w->u, n, r);
  kiwi__tri_combine(&w->v, n, r, b[0], (size_t)terms, even, powers);
}

/* U and V of degree 13 from M^2, M^4, M^6 */
static void kiwi__pade13(kiwi__expm_work *w) {
  size_t n = w->n, r = w->r;
  const double *b = kiwi__b13;
  const kiwi__tri *p3[3] = {&w->m6, &w->m4, &w->m2};
  double c_u[3] = {b[13], b[11], b[9]}, c_u2[3] = {b[7], b[5], b[3]};
  double c_v[3] = {b[12], b[10], b[8]}, c_v2[3] = {b[6], b[4], b[2]};
  /* U = M [M6 (b13 M6 + b11 M4 + b9 M2) + b7 M6 + b5 M4 + b3 M2 + b1 I] */
  kiwi__tri_combine(&w->tmp, n, r, 0.0, 3, c_u, p3);
  kiwi__tri_mul(&w->m6, &w->tmp, &w->tmp2, n, r);
  const kiwi__tri *p4[4] = {&w->tmp2, &w->m6, &w->m4, &w->m2};
  double c_u4[4] = {1.0, c_u2[0], c_u2[1], c_u2[2]};
  kiwi__tri_combine(&w->tmp, n, r, b[1], 4, c_u4, p4);
  kiwi__tri_mul(&w->m, &w->tmp, &w->u, n, r);
  /* V = M6 (b12 M6 + b10 M4 + b8 M2) + b6 M6 + b4 M4 + b2 M2 + b0 I */
  kiwi__tri_combine(&w->tmp, n, r, 0.0, 3, c_v, p3);
  kiwi__tri_mul(&w->m6, &w->tmp, &w->tmp2, n, r);
  double c_v4[4] = {1.0, c_v2[0], c_v2[1], c_v2[2]};
  kiwi__tri_combine(&w->v, n, r, b[0], 4, c_v4, p4);
}

/*
 * R = (V - U)^-1 (V + U), into w->m, by LAPACK dgesv on the full matrices.
 * P = V - U and Q = V + U are polynomials in M, so they commute and
 * R = Q P^-1 too; transposing, P^T R^T = Q^T. A row-major array is the
 * column-major array of the transpose, so handing the row-major P and Q to
 * the column-major solver yields R^T column-major, i.e. R row-major, with
 * no transposed copies.
 */
static int kiwi__pade_solve(kiwi__expm_work *w, const char *who,
                            kiwi_error *err) {
  size_t n = w->n, r = w->r, full = n + r;
  double *p =
      malloc(2 * full * full * sizeof(double) + full * sizeof(lapack_int));
  if (p == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *q = p + full * full;
  lapack_int *piv = (lapack_int *)(q + full * full);
  for (size_t i = 0; i < full; ++i) {
    for (size_t j = 0; j < full; ++j) {
      double u = 0.0, v = 0.0;
      if (i < n) { /* the top block row [A E] */
        u = w->u.a[i * full + j];
        v = w->v.a[i * full + j];
      } else if (j >= n) {
        u = w->u.c[(i - n) * r + j - n];
        v = w->v.c[(i - n) * r + j - n];
      }
      p[i * full + j] = v - u;
      q[i * full + j] = v + u;
    }
  }
  /* the _work form skips LAPACKE's NaN scan: M t was checked finite */
  lapack_int info =
      LAPACKE_dgesv_work(LAPACK_COL_MAJOR, (lapack_int)full, (lapack_int)full,
                         p, (lapack_int)full, piv, q, (lapack_int)full);
  if (info == 0) {
    memcpy(w->m.a, q, n * full * sizeof(double)); /* the top block row */
    for (size_t i = 0; i < r; ++i) {
      memcpy(w->m.c + i * r, q + (n + i) * full + n, r * sizeof(double));
    }
  }
  free(p);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the Pade denominator of the matrix exponential is "
                      "singular (LAPACK dgesv info = %d)",
                      who, (int)info);
  }
  return KIWI_OK;
}

/*
 * The same solve when N = 0 (every sampled model but the first-order
 * hold), from the structure the Pade polynomials inherit. Then U has a
 * zero bottom block and V the bottom block b0 I; and a state whose column
 * of A is zero (a pure integrator, such as the Kiwi wheel angles: the set
 * Z, the rest D) has M e_z = 0, so U e_z = 0 and V e_z = b0 e_z exactly.
 * In the order (D, Z, inputs C), P = V - U is
 *     [P_DD 0 P_DC; P_ZD b0 I P_ZC; 0 0 b0 I]
 * and, as in kiwi__pade_solve, R = Q P^-1 (P and Q commute), i.e. R P = Q
 * column block by column block:
 *     R(:, Z) = e_Z,   R(:, D) = (Q(:, D) - e_Z P_ZD) P_DD^-1,
 *     R(:, C) = (Q(:, C) - R(:, D) P_DC - R(:, Z) P_ZC) / b0,
 * with the bottom rows [0 0 I]: one LU of P_DD alone (LAPACK dgetf2 and
 * dgetrs; for the Kiwi model 6 x 6 instead of 12 x 12). The transposed
 * system P_DD^T R(:, D)^T = Q(:, D)^T is what dgetrs solves.
 */
static int kiwi__pade_solve_hold(kiwi__expm_work *w, const double *A,
                                 const char *who, kiwi_error *err) {
  size_t n = w->n, r = w->r, full = n + r;
  double b0 = w->v.c[0];
  size_t *order = malloc(n * sizeof(size_t) + 1);
  int *in_d = calloc(n + 1, sizeof(int));
  size_t nd = 0;
  for (size_t j = 0; order != NULL && in_d != NULL && j < n; ++j) {
    int zero = 1;
    for (size_t i = 0; zero && i < n; ++i) {
      zero = A[i * n + j] == 0.0;
    }
    if (!zero) {
      in_d[j] = 1;
      order[nd++] = j; /* the dynamic states D, in order */
    }
  }
  double *lu = malloc((nd * nd + nd * n + 1) * sizeof(double));
  kiwi__fint *piv = malloc((nd + 1) * sizeof(kiwi__fint));
  if (order == NULL || in_d == NULL || lu == NULL || piv == NULL) {
    free(order);
    free(in_d);
    free(lu);
    free(piv);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *x = lu + nd * nd; /* Q(:, D)^T: nd x n, column-major */
  const double *u = w->u.a, *v = w->v.a;
  for (size_t a = 0; a < nd; ++a) {
    for (size_t b = 0; b < nd; ++b) { /* P_DD^T, column-major */
      size_t at = order[b] * full + order[a];
      lu[b * nd + a] = v[at] - u[at];
    }
    for (size_t i = 0; i < n; ++i) { /* Q(:, D) - e_Z P_ZD */
      size_t at = i * full + order[a];
      x[i * nd + a] = in_d[i] ? v[at] + u[at] : 2.0 * u[at];
    }
  }
  kiwi__fint fnd = (kiwi__fint)nd, fn = (kiwi__fint)n, info = 0;
  if (nd > 0) {
    dgetf2_(&fnd, &fnd, lu, &fnd, piv, &info);
    if (info == 0) {
      dgetrs_("N", &fnd, &fn, lu, &fnd, piv, x, &fnd, &info, 1);
    }
  }
  if (info == 0) {
    double *R = w->m.a;
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) { /* R(:, Z) = e_Z */
        R[i * full + j] = !in_d[j] && i == j ? 1.0 : 0.0;
      }
      for (size_t a = 0; a < nd; ++a) { /* R(:, D) */
        R[i * full + order[a]] = x[i * nd + a];
      }
      for (size_t c = n; c < full; ++c) { /* R(:, C) */
        double sum = v[i * full + c] + u[i * full + c];
        for (size_t k = 0; k < n; ++k) {
          double pkc = v[k * full + c] - u[k * full + c];
          sum -= R[i * full + k] * pkc;
        }
        R[i * full + c] = sum / b0;
      }
    }
    for (size_t i = 0; i < r; ++i) {
      for (size_t j = 0; j < r; ++j) {
        w->m.c[i * r + j] = i == j ? 1.0 : 0.0;
      }
    }
  }
  free(order);
  free(in_d);
  free(lu);
  free(piv);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the Pade denominator of the matrix exponential is "
                      "singular (LAPACK dgetf2/dgetrs info = %d)",
                      who, (int)info);
  }
  return KIWI_OK;
}

int kiwi__expm_block(const double *A, const double *E, const double *N,
                     size_t n, size_t r, double t, double *F, double *G,
                     double *H, const char *who, kiwi_error *err) {
  kiwi__expm_work w;
  w.n = n;
  w.r = r;
  size_t size = kiwi__tri_size(n, r);
  w.block = malloc(8 * size * sizeof(double));
  if (w.block == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  kiwi__tri *all[8] = {&w.m, &w.m2, &w.m4, &w.m6, &w.u, &w.v, &w.tmp, &w.tmp2};
  for (int k = 0; k < 8; ++k) {
    kiwi__tri_bind(all[k], w.block + (size_t)k * size, n, r);
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      w.m.a[i * (n + r) + j] = t * A[i * n + j];
    }
    for (size_t j = 0; j < r; ++j) {
      w.m.a[i * (n + r) + n + j] = E != NULL ? t * E[i * r + j] : 0.0;
    }
  }
  for (size_t k = 0; k < r * r; ++k) {
    w.m.c[k] = N != NULL ? t * N[k] : 0.0;
  }
  double norm = kiwi__tri_norm1(&w.m, n, r);
  int status = KIWI_OK;
  if (!isfinite(norm)) {
    status = kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: the argument of the matrix exponential is not "
                        "finite (overflow in M t)",
                        who);
  }
  int squarings = 0;
  if (status == KIWI_OK) {
    kiwi__tri_mul(&w.m, &w.m, &w.m2, n, r);
    int degree = 13;
    static const int degrees[4] = {3, 5, 7, 9};
    for (int k = 0; k < 4; ++k) {
      if (norm <= kiwi__theta[k]) {
        degree = degrees[k];
        break;
      }
    }
    if (degree == 13 && norm > kiwi__theta[4]) {
      squarings = (int)ceil(log2(norm / kiwi__theta[4]));
      if (squarings > 1000) {
        status = kiwi__fail(err, KIWI_ENUMERIC,
                            "%s: |M t| = %g is too large for the matrix "
                            "exponential",
                            who, norm);
      } else {
        double scale = ldexp(1.0, -squarings);
        double s2 = scale * scale;
        for (size_t k = 0; k < size; ++k) {
          w.block[k] *= scale;     /* M */
          w.block[size + k] *= s2; /* M^2 */
        }
      }
    }
    if (status == KIWI_OK) {
      if (degree >= 5) {
        kiwi__tri_mul(&w.m2, &w.m2, &w.m4, n, r);
      }
      if (degree >= 7) {
        kiwi__tri_mul(&w.m4, &w.m2, &w.m6, n, r);
      }
      if (degree == 9) {
        kiwi__tri_mul(&w.m6, &w.m2, &w.tmp2, n, r); /* M^8 */
      }
      if (degree == 13) {
        kiwi__pade13(&w);
      } else {
        kiwi__pade_low(&w, degree);
      }
      /* with r = 0 there is no bottom block to hold b0: the full solve */
      status = N == NULL && r > 0 ? kiwi__pade_solve_hold(&w, A, who, err)
                                  : kiwi__pade_solve(&w, who, err);
    }
  }
  for (int k = 0; status == KIWI_OK && k < squarings; ++k) {
    kiwi__tri_mul(&w.m, &w.m, &w.tmp, n, r);
    memcpy(w.m.a, w.tmp.a, size * sizeof(double));
  }
  int overflow = 0; /* an OR of comparisons: the loop vectorises */
  for (size_t k = 0; k < size; ++k) {
    overflow |= !(fabs(w.block[k]) <= DBL_MAX);
  }
  if (status == KIWI_OK && overflow) {
    status = kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: the matrix exponential overflows a double "
                        "(|M t| = %g)",
                        who, norm);
  }
  /* M e_j = 0 gives exp(M t) e_j = e_j exactly: keep such columns (the
   * Kiwi model's integrators) free of the Pade approximant's rounding */
  for (size_t j = 0; status == KIWI_OK && j < n + r; ++j) {
    int zero = 1;
    for (size_t i = 0; zero && i < n; ++i) {
      zero =
          (j < n ? A[i * n + j] : (E != NULL ? E[i * r + j - n] : 0.0)) == 0.0;
    }
    for (size_t i = 0; zero && j >= n && i < r; ++i) {
      zero = (N != NULL ? N[i * r + j - n] : 0.0) == 0.0;
    }
    if (!zero) {
      continue;
    }
    for (size_t i = 0; i < n; ++i) {
      w.m.a[i * (n + r) + j] = i == j ? 1.0 : 0.0;
    }
    for (size_t i = 0; j >= n && i < r; ++i) {
      w.m.c[i * r + j - n] = i == j - n ? 1.0 : 0.0;
    }
  }
  if (status == KIWI_OK) {
    for (size_t i = 0; i < n; ++i) {
      memcpy(F + i * n, w.m.a + i * (n + r), n * sizeof(double));
      if (G != NULL) {
        memcpy(G + i * r, w.m.a + i * (n + r) + n, r * sizeof(double));
      }
    }
    if (H != NULL) {
      memcpy(H, w.m.c, r * r * sizeof(double));
    }
  }
  free(w.block);
  return status;
}
