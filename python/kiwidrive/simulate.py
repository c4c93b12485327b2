"""Continuous simulation by SUNDIALS CVODE (kiwi/simulate.h,
kiwi/extended.h): a linear system, or a robot's extended model (voltage
limit, Coulomb and Stribeck friction, the pose), driven by a table of
inputs. The GIL is released while CVODE runs."""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._arrays import as_matrix, as_vector, empty, ptr
from ._errors import check, new_error
from ._kiwi import ffi, lib
from .lti import LTI, _sim_options
from .params import Params

__all__ = ["ExtendedModel", "extended_model", "simulate"]


class ExtendedModel:
    """The nonlinear drivetrain of a robot (kiwi_extended_simulate): its
    linear model's states, then the global pose x, y (m), phi_z (rad); the
    linear model's outputs, then the pose. saturation clips every voltage
    to V_supply, friction adds each wheel's Tc_i, Ts_i."""

    def __init__(self, params: Params, saturation: bool = False,
                 friction: bool = False) -> None:
        self.params = params.copy()
        self.saturation = bool(saturation)
        self.friction = bool(friction)
        base = _model_of(self.params)
        self.inputs = base.inputs
        self.states = base.states + 3
        self.outputs = base.outputs + 3

    def _options(self):
        ext = ffi.new("kiwi_extended_options *")
        lib.kiwi_extended_options_init(ext, lib.KIWI_EXTENDED_OPTIONS_VERSION)
        ext.saturation = int(self.saturation)
        ext.friction = int(self.friction)
        return ext


def _model_of(params):
    from .lti import model
    return model(params)


def extended_model(params: Params, saturation: bool = False,
                   friction: bool = False) -> ExtendedModel:
    """The robot's extended model (ExtendedModel): the pose always, the
    voltage limit (V_supply) and friction (Tc_i, Ts_i) when asked."""
    return ExtendedModel(params, saturation, friction)


def simulate(sys: LTI | ExtendedModel, t: ArrayLike,
             u: ArrayLike | None = None, x0: ArrayLike | None = None,
             hold: str = "zoh", rtol: float | None = None,
             atol: float | None = None, return_x: bool = False):
    """Simulates a continuous LTI or an ExtendedModel on the times t (s,
    increasing) from x0 (None: rest), u given at those times (shape
    (len(t), inputs), held from each time to the next ("zoh") or linear
    between them ("linear"); None: zero). Returns y (len(t), outputs), and
    with return_x also x (len(t), states)."""
    if not isinstance(sys, (LTI, ExtendedModel)):
        raise TypeError("simulate: an LTI or an ExtendedModel, not "
                        f"{type(sys).__name__}")
    t = as_vector(t, None, "t")
    count = t.size
    if count == 0:
        raise ValueError("simulate: t is empty")
    m, n, p = sys.inputs, sys.states, sys.outputs
    values = np.zeros((count, m)) if u is None else as_matrix(
        np.asarray(u, dtype=np.float64).reshape(count, -1) if np.ndim(u) == 1
        and m == 1 else u, (count, m), "u")
    x0v = None if x0 is None else as_vector(x0, n, "x0")
    if hold not in ("zoh", "linear"):
        raise ValueError(f"simulate: hold '{hold}': zoh or linear")
    kind = lib.KIWI_INPUT_HOLD if hold == "zoh" else lib.KIWI_INPUT_LINEAR
    source = ffi.new("kiwi_input *")
    lib.kiwi_input_init(source, lib.KIWI_INPUT_VERSION)
    source.kind = kind
    source.values = ptr(values)
    source.times = ptr(t)
    source.count = count
    y = empty(count, p)
    x = empty(count, n) if return_x else None
    options = _sim_options(rtol, atol)
    err = new_error()
    if isinstance(sys, ExtendedModel):
        status = lib.kiwi_extended_simulate(
            sys.params._handle, sys._options(), ptr(x0v), source, ptr(t),
            count, options, ptr(y), count * p, ptr(x),
            count * n if return_x else 0, err)
    else:
        status = lib.kiwi_lti_simulate(sys._handle, ptr(x0v), source, ptr(t),
                                       count, options, ptr(y), count * p,
                                       ptr(x), count * n if return_x else 0,
                                       err)
    check(status, err)
    return (y, x) if return_x else y
