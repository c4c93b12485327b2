/*
 * Private: the frequency response evaluator shared by kiwi_lti_freqresp,
 * the margins and the singular values: the complex Schur form of the
 * scaled A computed once, then G(s) at any point for one triangular solve.
 */
#ifndef KIWI_SRC_ANALYSIS_RESPONSE_H
#define KIWI_SRC_ANALYSIS_RESPONSE_H

#include <stddef.h>

#include "kiwi/lti.h"
#include "kiwi/status.h"

typedef struct kiwi__response {
  size_t n, m, p;
  double ts;                   /* the system's sampling time, s */
  const double *D;             /* the system's D (p x m) */
  double tiny;                 /* |s - lambda| at or below: s is a pole */
  double *t, *bt, *ct, *x, *g; /* the Schur form's parts and G(s) */
  double *diagonal;            /* the eigenvalues t_ii */
  double *block;
  double *re, *im; /* H at the last point, p x m row-major each */
} kiwi__response;

/* The evaluator of sys (n >= 0). KIWI_ENOMEM, KIWI_ENUMERIC (zgees). */
int kiwi__response_open(kiwi__response *r, const kiwi_lti *sys, const char *who,
                        kiwi_error *err);

/* H at s = jw (continuous) or z = e^(jwT) (discrete), w in rad/s, into
 * r->re and r->im (not D-exact on structurally empty pairs: the caller
 * decides). KIWI_ESINGULAR when the point is (numerically) a pole. */
int kiwi__response_at(kiwi__response *r, double w);

/* H at the complex point s = sr + j si itself. */
int kiwi__response_at_point(kiwi__response *r, double sr, double si);

void kiwi__response_close(kiwi__response *r);

#endif /* KIWI_SRC_ANALYSIS_RESPONSE_H */
