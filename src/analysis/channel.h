/*
 * Private: one input-output channel of a system, reduced first by structure
 * and then numerically to its minimal realisation, and what the analyses
 * read off it (poles, zeros, gain, value at a point, DC gain).
 *
 * Structure first, as MATLAB's sminreal: in the directed graph of the
 * nonzero patterns (u_j -> x_k where B(k,j) != 0, x_l -> x_k where
 * A(k,l) != 0, x_k -> y_i where C(i,k) != 0) a state that input j cannot
 * reach, or that output i cannot see, plays no part in G_ij, exactly; a
 * channel with no path at all is the constant D(i,j), whatever the
 * rounding. What is left is balanced (SLICOT TB01ID) and reduced to its
 * controllable and observable part by the orthogonal staircases of
 * staircase.h, whose rank decisions are relative to the norms of the
 * channel's own A, b and c. The shortest path length bounds the relative
 * degree from below, so a channel has at most (minimal order - that bound)
 * finite zeros.
 */
#ifndef KIWI_SRC_CHANNEL_H
#define KIWI_SRC_CHANNEL_H

#include <stddef.h>

#include "kiwi/lti.h"
#include "kiwi/status.h"

/* A path length that stands for "no path". */
#define KIWI__NO_PATH ((size_t)-1)

/* Shortest paths in the graph of a system's nonzero patterns. */
typedef struct kiwi__paths {
  size_t n, m, p;
  size_t *from_input; /* m x n: u_j -> x_k, 1 when B(k,j) != 0 */
  size_t *to_output;  /* p x n: x_k -> y_i, 0 when C(i,k) != 0 */
} kiwi__paths;

int kiwi__paths_create(kiwi__paths *paths, const kiwi_lti *sys, const char *who,
                       kiwi_error *err);
void kiwi__paths_free(kiwi__paths *paths);

/* The structural lower bound on the relative degree of G_ij: 0 when
 * D(i,j) != 0, otherwise the shortest path u_j -> y_i (a path through k
 * states has length k and first Markov parameter C A^(k-1) B);
 * KIWI__NO_PATH when G_ij is the constant D(i,j) = 0. */
size_t kiwi__paths_relative_degree(const kiwi__paths *paths,
                                   const kiwi_lti *sys, size_t i, size_t j);

/* 1 when some path joins u_j to y_i through the states. */
int kiwi__paths_connect(const kiwi__paths *paths, size_t i, size_t j);

/* A channel G_ij = c (sI - A)^-1 b + d on its minimal realisation. */
typedef struct kiwi__channel {
  size_t order;           /* states of the minimal realisation */
  size_t relative_degree; /* structural lower bound; KIWI__NO_PATH: G = 0 */
  double *a, *b, *c;      /* column-major, order x order, order, order */
  double d;
  double ts;     /* s, 0 = continuous */
  double tol;    /* the rank tolerance it was reduced with */
  double a_norm; /* ||A||_F of the balanced structural part */
  double *block;
} kiwi__channel;

/*
 * Channel (i, j) of sys, reduced with rank tolerance tol (> 0). `paths`
 * comes from kiwi__paths_create(sys). Free with kiwi__channel_free.
 */
int kiwi__channel_create(kiwi__channel *ch, const kiwi_lti *sys,
                         const kiwi__paths *paths, size_t i, size_t j,
                         double tol, const char *who, kiwi_error *err);
void kiwi__channel_free(kiwi__channel *ch);

/*
 * The zero-pole-gain form: G(s) = gain prod(s - z) / prod(s - p), with
 * ch->order poles (eigenvalues of the minimal A, LAPACK dgeev) and *nz
 * zeros (invariant zeros of the minimal realisation, kiwi__zeros_scaled),
 * both sorted (re, im) pairs in arrays of 2 * order doubles; the gain is
 * matched to G at a point of modulus twice the largest root, where every
 * factor is well conditioned, with time, b and c scaled to unit size
 * (KIWI_ENUMERIC when the gain itself overflows a double). A channel that
 * is zero has gain 0 and no
 * roots. *poles_at and *zeros_at (each may be NULL) receive how many poles
 * and zeros lie at s = 0 (z = 1 for a discrete channel), as multiplicities
 * decided with the channel's rank tolerance; those roots are set to
 * exactly 0 (1).
 */
int kiwi__channel_zpk(const kiwi__channel *ch, double *zeros, size_t *nz,
                      double *poles, double *gain, size_t *zeros_at,
                      size_t *poles_at, const char *who, kiwi_error *err);

/*
 * G(0) (continuous) or G(1) (discrete). A pole there (a multiplicity
 * decided with the rank tolerance) makes it +-INFINITY with the sign of G
 * approaching from s -> 0+ (z -> 1+), and *infinite = 1. Otherwise
 * d - c A^-1 b (d + c (I - A)^-1 b) by an LU solve. KIWI_ENUMERIC when a
 * finite gain overflows a double.
 */
int kiwi__channel_dc_gain(const kiwi__channel *ch, double *value, int *infinite,
                          const char *who, kiwi_error *err);

/*
 * Invariant zeros of the column-major (a: n x n, b: n x m, c: p x n, d: p x
 * m; leading dimensions n, n, p, p; none modified) by SLICOT AB08ND after
 * scaling time by ||A||, each input to a unit column of [B; D] and each
 * output to a unit row of [C D]: rescalings that move no zero (times ||A||)
 * and make AB08ND's rank decisions, relative to the whole system matrix,
 * see every block at its own size. Then LAPACK dggev on the reduced
 * pencil. `zeros` holds 2 n doubles; *rank (may be NULL) receives the
 * normal rank. *at (may be NULL) receives the multiplicity of the zero at
 * `shift` (real), decided with tol on the reduced pencil.
 */
int kiwi__zeros_scaled(size_t n, size_t m, size_t p, const double *a,
                       const double *b, const double *c, const double *d,
                       double tol, int balance, double *zeros, size_t *count,
                       size_t *rank, double shift, size_t *at, const char *who,
                       kiwi_error *err);

#endif /* KIWI_SRC_CHANNEL_H */
