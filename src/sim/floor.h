/*
 * Private: the floor's loads on the wheels (the extended model's floor
 * effect, docs/model.md section 8): rolling resistance, and the friction
 * of the passive rollers as the wheel is dragged along its own shaft.
 *
 * Wheel i touches the floor at p_i = l n_i, n_i its shaft axis in the
 * body frame. The normal loads N_i carry the weight m_r g with the centre
 * of mass at (x_com, y_com): sum N_i = m_r g, sum N_i p_i = m_r g c.
 *
 *  * rolling resistance opposes the wheel's rolling: a torque at the wheel
 *    crr N_i r tanh(w_i / w_coulomb), w_i = phi_i' (rad/s);
 *  * the rollers slide at s_i = n_i . v (m/s; v = (xi', eta') = T4 w, the
 *    turning adds nothing along n_i) and are resisted by a force along
 *    -n_i of mu_roller N_i tanh(s_i / v_roller) + b_roller s_i (N). The
 *    forces make a body wrench W (no moment: each acts through S's ray),
 *    which reaches the wheel coordinates as T4' W (virtual power).
 *
 * Turning on the spot (v = 0) slides no roller: only driving excites the
 * roller friction, which is why the identification runs could not see it.
 */
#ifndef KIWI_SRC_SIM_FLOOR_H
#define KIWI_SRC_SIM_FLOOR_H

#include "kiwi/params.h"
#include "kiwi/status.h"

typedef struct kiwi__floor {
  double axis[3][2]; /* n_i, the shaft axes in the body frame */
  double rolling[3]; /* crr N_i r, N*m at the wheel */
  double coulomb[3]; /* mu_roller N_i, N */
  double v_roller;   /* m/s */
  double b_roller;   /* N*s/m */
  double w_coulomb;  /* rad/s */
  double T4[9];      /* body velocity per wheel speed */
  double slip[3];    /* fractions of xi', eta', omega lost to slip */
} kiwi__floor;

/* The floor of `params` (its crr, mu_roller, v_roller, b_roller, x_com,
 * y_com, slip_*). KIWI_EARG when the centre of mass lies outside the
 * wheels' triangle (a normal load would be negative). */
int kiwi__floor_setup(kiwi__floor *f, const kiwi_params *params,
                      const char *who, kiwi_error *err);

/* The normal loads N_i (N) of a layout's wheels (kiwi/layout.h), the
 * minimum-norm solution of sum N_i = W, sum N_i p_i = W c with
 * W = m_r g, p_i = (x_i, y_i) and c = (x_com, y_com). For three wheels it
 * is the unique (statically determinate) one; for more the rigid body
 * leaves the loads undetermined and these are the most even ones, those
 * of equally stiff suspensions. KIWI_ESINGULAR when the contact points
 * lie on one line, KIWI_EARG when a load would be negative (the centre of
 * mass outside the wheels' support). normal has room for N values. */
int kiwi__layout_normal_loads(const kiwi_params *params, double *normal,
                              const char *who, kiwi_error *err);

/* The floor's load torques at the wheels (N*m, positive against a
 * positive wheel speed) at wheel speeds w (rad/s), and, when jac is not
 * NULL, d tau_i / d w_j into jac (3 x 3 row-major). */
void kiwi__floor_torques(const kiwi__floor *f, const double w[3], double tau[3],
                         double *jac);

#endif /* KIWI_SRC_SIM_FLOOR_H */
