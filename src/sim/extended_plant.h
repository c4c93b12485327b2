/*
 * Private: the extended model (kiwi/extended.h) as a plant of the CVODE
 * driver (sim/plant.h), for the batch and the live simulators.
 */
#ifndef KIWI_SRC_SIM_EXTENDED_PLANT_H
#define KIWI_SRC_SIM_EXTENDED_PLANT_H

#include "kiwi/extended.h"
#include "sim/plant.h"

/* A wheel's smoothed Coulomb friction with its Stribeck peak at speed w
 * (rad/s): tc, ts (N*m at the wheel; ts 0: no peak), w_coulomb and
 * w_stribeck (rad/s); its derivative d tau / d w into *slope. The Kiwi's
 * and every layout's extended model share it. */
double kiwi__friction_torque(double w, double tc, double ts, double w_coulomb,
                             double w_stribeck, double *slope);

/* The plant of the extended model of `params`; its model is malloc'd into
 * *storage, for the caller to free(). */
int kiwi__extended_plant(kiwi__plant *plant, void **storage,
                         const kiwi_params *params,
                         const kiwi_extended_options *ext, const char *who,
                         kiwi_error *err);

/* The extended model of a general layout (layout_plant.c): the linear
 * model's 6 + N states, then the pose x, y, phi_z; its 3 N + 3 outputs,
 * then the pose. kiwi__extended_plant gives it for a layout. */
int kiwi__layout_plant(kiwi__plant *plant, void **storage,
                       const kiwi_params *params,
                       const kiwi_extended_options *ext, const char *who,
                       kiwi_error *err);

/* The drive plant of the same model: for a Kiwi 6 states, the wheel
 * speeds (rad/s) and currents (A) of states 3..8 (kiwi/model.h), 3 inputs
 * (V), the 6 states as outputs; for a layout of N wheels
 * kiwi__layout_drive_plant's. Its outputs are always the N wheel speeds,
 * then the N currents; for loops that need neither the wheel angles nor
 * the pose (kiwi_run_simulate). */
int kiwi__drive_plant(kiwi__plant *plant, void **storage,
                      const kiwi_params *params,
                      const kiwi_extended_options *ext, const char *who,
                      kiwi_error *err);

/* The drive plant of a layout's extended model `model` (the storage
 * kiwi__layout_plant made) into *plant: N + 3 states, the body velocity
 * and the currents; N inputs (V); outputs the N wheel speeds (rad/s),
 * then the N currents (A). */
void kiwi__layout_drive(kiwi__plant *plant, const void *model);

#endif /* KIWI_SRC_SIM_EXTENDED_PLANT_H */
