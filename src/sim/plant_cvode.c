/*
 * The CVODE callbacks of every plant (sim/plant.h): the rhs asks the
 * binding for u(t) and evaluates the plant; the Jacobian fills CVODE's
 * dense or CSR matrix, whichever the plant has.
 */
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "sim/plant.h"

int kiwi__plant_rhs(sunrealtype t, N_Vector x, N_Vector dx, void *data) {
  kiwi__plant_binding *b = data;
  if (b->input != NULL) {
    int status = b->input(b->context, t, b->u);
    if (status != 0) {
      return status;
    }
  }
  b->plant->rhs(b->plant->model, N_VGetArrayPointer(x), b->u,
                N_VGetArrayPointer(dx));
  return 0;
}

int kiwi__plant_jacobian(sunrealtype t, N_Vector x, N_Vector fx, SUNMatrix J,
                         void *data, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)t, (void)fx, (void)t1, (void)t2, (void)t3;
  const kiwi__plant *plant = ((kiwi__plant_binding *)data)->plant;
  if (plant->nnz > 0) {
    plant->sparse_jacobian(plant->model, N_VGetArrayPointer(x),
                           SM_INDEXPTRS_S(J), SM_INDEXVALS_S(J), SM_DATA_S(J));
  } else {
    plant->jacobian(plant->model, N_VGetArrayPointer(x), SM_DATA_D(J),
                    (size_t)SM_ROWS_D(J));
  }
  return 0;
}
