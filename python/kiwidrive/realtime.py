"""Real-time pieces (kiwi/stepper.h, kiwi/controller.h, kiwi/live.h): the
allocation-free discrete step of a sampled model, a discrete controller,
and a live simulation whose inputs change while it runs. Stepper.run and
Controller.run step a whole NumPy array in one C call."""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._arrays import as_matrix, as_vector, empty, ptr
from ._errors import check, create, new_error
from ._kiwi import ffi, lib
from .lti import LTI, _sim_options
from .simulate import ExtendedModel

__all__ = ["Stepper", "Controller", "Live"]


class Stepper:
    """x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k] of a discrete LTI,
    from x = 0 (or reset(x0))."""

    def __init__(self, sys: LTI) -> None:
        if not isinstance(sys, LTI):
            raise TypeError("Stepper: a discrete LTI")
        self._handle = ffi.gc(create(lib.kiwi_stepper_create, "kiwi_stepper",
                                     sys._handle), lib.kiwi_stepper_free)
        self.states = int(lib.kiwi_stepper_state_count(self._handle))
        self.inputs = int(lib.kiwi_stepper_input_count(self._handle))
        self.outputs = int(lib.kiwi_stepper_output_count(self._handle))
        self._y = empty(self.outputs)
        self._y_ptr = ffi.from_buffer("double[]", self._y)

    def reset(self, x0: ArrayLike | None = None) -> None:
        """The state x0 (None: zero)."""
        x = None if x0 is None else as_vector(x0, self.states, "x0")
        lib.kiwi_stepper_reset(self._handle, ptr(x))

    def step(self, u: ArrayLike, out: np.ndarray | None = None
             ) -> np.ndarray:
        """One step with input u (inputs values): y[k], a new array, or
        written into `out` (a float64 array of `outputs` values) and
        returned, without allocating. A C-contiguous float64 u of the
        right size goes to C as it is (the real-time path: 2.5 us a call
        on the development machine, docs/python.md); anything else is
        converted and checked first."""
        if not (type(u) is np.ndarray and u.dtype == np.float64
                and u.size == self.inputs and u.flags.c_contiguous):
            u = as_vector(u, self.inputs, "u", finite=False)
        if out is None:
            lib.kiwi_stepper_step(self._handle, ffi.from_buffer("double[]", u),
                                  self._y_ptr)
            return self._y.copy()
        if not (type(out) is np.ndarray and out.dtype == np.float64
                and out.size == self.outputs and out.flags.c_contiguous
                and out.flags.writeable):
            raise ValueError(f"out: a writeable C-contiguous float64 array "
                             f"of {self.outputs} values")
        lib.kiwi_stepper_step(self._handle, ffi.from_buffer("double[]", u),
                              ffi.from_buffer("double[]", out))
        return out

    def run(self, u: ArrayLike) -> np.ndarray:
        """len(u) steps with the rows of u (steps, inputs) in one C call:
        y (steps, outputs)."""
        u = np.asarray(u, dtype=np.float64)
        steps = u.shape[0] if u.ndim >= 1 else 0
        u = as_matrix(u, (steps, self.inputs), "u")
        y = empty(steps, self.outputs)
        if steps:
            lib.kiwi_stepper_run(self._handle, ptr(u), ptr(y), steps)
        return y

    @property
    def state(self) -> np.ndarray:
        """x[k], a copy."""
        data = lib.kiwi_stepper_state(self._handle)
        return np.frombuffer(ffi.buffer(data, 8 * self.states),
                             np.float64).copy() if self.states else empty(0)


class Controller:
    """A discrete control law whose first `references` inputs are
    references r and the rest the plant's measurements y, its outputs the
    plant's inputs u (kiwi_controller)."""

    def __init__(self, law: LTI, references: int = 0) -> None:
        if not isinstance(law, LTI):
            raise TypeError("Controller: a discrete LTI law")
        if not isinstance(references, int) or references < 0:
            raise ValueError("Controller: references, a count >= 0")
        self._handle = ffi.gc(create(lib.kiwi_controller_create,
                                     "kiwi_controller", law._handle,
                                     references), lib.kiwi_controller_free)
        h = self._handle
        self.references = int(lib.kiwi_controller_reference_count(h))
        self.measurements = int(lib.kiwi_controller_measurement_count(h))
        self.outputs = int(lib.kiwi_controller_output_count(h))
        self.states = int(lib.kiwi_controller_state_count(h))
        self.ts = lib.kiwi_controller_ts(h)
        self._u = empty(self.outputs)

    def reset(self, x0: ArrayLike | None = None) -> None:
        x = None if x0 is None else as_vector(x0, self.states, "x0")
        lib.kiwi_controller_reset(self._handle, ptr(x))

    def step(self, r: ArrayLike, y: ArrayLike) -> np.ndarray:
        """One sample: the voltages u for references r and measurements y."""
        r = as_vector(r, self.references, "r") if self.references else None
        y = as_vector(y, self.measurements, "y")
        lib.kiwi_controller_step(self._handle, ptr(r), ptr(y), ptr(self._u))
        return self._u.copy()

    def set_limits(self, lower: ArrayLike | None = None,
                   upper: ArrayLike | None = None,
                   W: ArrayLike | None = None) -> None:
        """Clip the outputs to [lower, upper] (each may be None: no limit)
        and, with the anti-windup gain W (states x outputs; see
        kiwidrive.antiwindup), pull the state back while one is clipped
        (kiwi_controller_set_limits). All None removes the limits."""
        lo = None if lower is None else as_vector(lower, self.outputs,
                                                  "lower")
        hi = None if upper is None else as_vector(upper, self.outputs,
                                                  "upper")
        gain = None if W is None else as_matrix(W, (self.states,
                                                    self.outputs), "W")
        err = new_error()
        check(lib.kiwi_controller_set_limits(self._handle, ptr(lo), ptr(hi),
                                             ptr(gain), err), err)

    @property
    def saturated(self) -> int:
        """How many steps had an output clipped."""
        return int(lib.kiwi_controller_saturated_count(self._handle))


class Live:
    """A simulation that runs while its inputs change (kiwi_live): of a
    continuous LTI or an ExtendedModel. set_input(u), advance(dt), read()
    -> (t, x, y); safe to feed from one thread while another advances."""

    def __init__(self, sys: LTI | ExtendedModel, rtol: float | None = None,
                 atol: float | None = None) -> None:
        out = ffi.new("kiwi_live **")
        err = new_error()
        options = _sim_options(rtol, atol)
        if isinstance(sys, ExtendedModel):
            status = lib.kiwi_live_create_extended(
                out, sys.params._handle, sys._options(), options, err)
        elif isinstance(sys, LTI):
            status = lib.kiwi_live_create(out, sys._handle, options, err)
        else:
            raise TypeError("Live: an LTI or an ExtendedModel")
        check(status, err)
        self._handle = ffi.gc(out[0], lib.kiwi_live_free)
        self.states = int(lib.kiwi_live_state_count(self._handle))
        self.inputs = int(lib.kiwi_live_input_count(self._handle))
        self.outputs = int(lib.kiwi_live_output_count(self._handle))

    def set_input(self, u: ArrayLike) -> None:
        """The inputs from now on (held)."""
        u = as_vector(u, self.inputs, "u")
        err = new_error()
        check(lib.kiwi_live_set_input(self._handle, ptr(u), self.inputs, err),
              err)

    def advance(self, dt: float) -> None:
        """Integrates dt more seconds (the GIL released)."""
        err = new_error()
        check(lib.kiwi_live_advance(self._handle, float(dt), err), err)

    def read(self) -> tuple[float, np.ndarray, np.ndarray]:
        """(t, x, y): the time (s), the state and the outputs now."""
        t = ffi.new("double *")
        x, y = empty(self.states), empty(self.outputs)
        err = new_error()
        check(lib.kiwi_live_read(self._handle, t, ptr(x), self.states, ptr(y),
                                 self.outputs, err), err)
        return t[0], x, y

    def reset(self) -> None:
        """Back to rest at t = 0."""
        lib.kiwi_live_reset(self._handle)
