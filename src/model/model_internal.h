/*
 * Private: what the model layer gives the layers above beyond kiwi/model.h.
 */
#ifndef KIWI_SRC_MODEL_INTERNAL_H
#define KIWI_SRC_MODEL_INTERNAL_H

#include "kiwi/params.h"
#include "kiwi/status.h"

/*
 * Mt^-1 = (diag(Theta_i) + n M)^-1, 3 x 3 row-major, 1/(kg m^2): the wheel
 * accelerations per wheel torque, which the extended model's friction
 * torques go through. The same factorisation and the same refusal of a
 * nearly singular layout (KIWI_ESINGULAR) as kiwi_model_create.
 */
int kiwi__model_inverse_inertia(const kiwi_params *params, double Minv[9],
                                kiwi_error *err);

/*
 * The Cholesky factor (upper, in place) of a body or driving-block inertia
 * Mt (symmetric positive definite, 3 x 3 row-major, kg m^2) and its
 * reciprocal condition number in the 1-norm (LAPACK dpotrf, dpocon); 0
 * when Mt is not positive definite. Solves with it lose about -log10 of
 * it in digits: kiwi_model_create and kiwi_layout_model refuse below
 * KIWI__MIN_RCOND.
 */
double kiwi__inertia_factor(double Mt[9]);

/* The smallest reciprocal condition number of Mt accepted: eps / rcond
 * bounds the relative error of the solves (A5 and A6 of the Kiwi), so
 * 1e-10 keeps 6 digits. */
#define KIWI__MIN_RCOND 1e-10

/*
 * The wheel-speed matrix H of any layout (N x 3 into H, room for
 * KIWI_LAYOUT_MAX_WHEELS rows): the Kiwi's closed form, or a layout's rows
 * after its wheels and rank are checked (KIWI_EPARAM, `who` in messages).
 */
int kiwi__layout_jacobian(const kiwi_params *params, double *H, const char *who,
                          kiwi_error *err);

/*
 * For a layout's extended model: G = Mt^-1 H^T (3 x N, row-major), the body
 * accelerations per wheel torque (a torque tau_i that wheel i loses to
 * friction gives b' -= G tau), and H (N x 3) beside it; Mt as in
 * kiwi_layout_model (the same refusals).
 */
int kiwi__layout_body_gain(const kiwi_params *params, double *G, double *H,
                           kiwi_error *err);

#endif /* KIWI_SRC_MODEL_INTERNAL_H */
