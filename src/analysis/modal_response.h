/*
 * Private: the frequency response evaluator of kiwi_lti_freqresp and
 * kiwi_lti_bode for systems whose A has a well-conditioned real modal form
 * (the Kiwi models): H at a point for two multiply-adds per channel and
 * eigenvalue, no solve (modal_response.c). Other systems keep the Schur
 * form of analysis/response.h.
 */
#ifndef KIWI_SRC_MODAL_RESPONSE_H
#define KIWI_SRC_MODAL_RESPONSE_H

#include <stddef.h>

#include "kiwi/lti.h"
#include "kiwi/status.h"

/* kiwi__modal_open's answer when the modal form is not to be used: not a
 * failure, so positive */
#define KIWI__MODAL_UNFIT 1

typedef struct kiwi__modal {
  size_t n, pairs, inputs; /* states; channels p m; inputs m */
  double ts;               /* the system's sampling time, s */
  double tiny;             /* |s - lambda| at or below: s is a pole */
  double radius;           /* max(1, |lambda|): above it the deflated form */
  double *wr, *wi; /* the eigenvalues (dgeev's order: pairs a + jb, a - jb) */
  double *first, *second;   /* per eigenvalue, p m channels each */
  double *bound;            /* p: the sizes of a point's terms, per output */
  double *size, *high_size; /* n x 2p: the terms' largest coefficients */
  double *markov_size;      /* q x p: the same of the Markov parameters */
  double *merged;           /* n: 1 where a real eigenvalue's term is in an
                               equal one's */
  double *high_first, *high_second; /* the same, of the deflated form */
  double *markov;                   /* q x p m: C A^i B */
  double *block;
} kiwi__modal;

/* The modal evaluator of sys (n >= 1). KIWI__MODAL_UNFIT, with err untouched
 * and nothing allocated, when the modal form is not accurate enough to use (the
 * caller falls back to the Schur form); KIWI_ENOMEM. */
int kiwi__modal_open(kiwi__modal *md, const kiwi_lti *sys, const char *who,
                     kiwi_error *err);

/* H(s) - D at s = sr + j si into re and im (p m values each, channel
 * i m + j). KIWI_ESINGULAR when s is (numerically) a pole, and
 * KIWI__MODAL_UNFIT when the terms of an output cancel too much there for
 * the sum to be accurate: the caller takes that point from the Schur
 * form. */
int kiwi__modal_at(kiwi__modal *md, double sr, double si, double *re,
                   double *im);

void kiwi__modal_close(kiwi__modal *md);

#endif /* KIWI_SRC_MODAL_RESPONSE_H */
