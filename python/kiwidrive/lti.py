"""State-space systems (kiwi/lti.h) and their analysis: poles, zeros,
structure, DC gain, transfer functions, frequency responses, step and
impulse responses, sampled models. Matrices are NumPy float64 arrays in
row-major order: A (n, n), B (n, m), C (p, n), D (p, m)."""
from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np
from numpy.typing import ArrayLike

from ._arrays import (as_matrix, as_vector, empty, floats, pairs_to_complex,
                      ptr, text)
from ._errors import check, create, new_error
from ._kiwi import ffi, lib
from .params import Params

__all__ = ["LTI", "model"]

_KINDS = {"states": lib.KIWI_LTI_STATE, "inputs": lib.KIWI_LTI_INPUT,
          "outputs": lib.KIWI_LTI_OUTPUT}


def _analysis_options():
    options = ffi.new("kiwi_analysis_options *")
    lib.kiwi_analysis_options_init(options, lib.KIWI_ANALYSIS_OPTIONS_VERSION)
    return options


def _c2d_options(method, prewarp):
    options = ffi.new("kiwi_c2d_options *")
    lib.kiwi_c2d_options_init(options, lib.KIWI_C2D_OPTIONS_VERSION)
    parsed = ffi.new("kiwi_c2d_method *")
    err = new_error()
    check(lib.kiwi_c2d_method_parse(text(method, "method"), parsed, err), err)
    options.method = parsed[0]
    if prewarp is not None:
        options.prewarp = float(prewarp)
    return options


def _sim_options(rtol, atol):
    options = ffi.new("kiwi_sim_options *")
    lib.kiwi_sim_options_init(options, lib.KIWI_SIM_OPTIONS_VERSION)
    if rtol is not None:
        options.rtol = float(rtol)
    if atol is not None:
        options.atol = float(atol)
    return options


class LTI:
    """A linear time-invariant system x' = A x + B u, y = C x + D u
    (continuous, ts None) or x[k+1] = A x[k] + B u[k] (discrete, ts in s).

    LTI(A, B, C, D=None, ts=None, names=None): D defaults to zeros; names
    is a dict with "states", "inputs", "outputs", each a list of names or
    (name, unit) pairs. A system with no states (a static gain) takes
    A = B = C = None and D of shape (p, m)."""

    def __init__(self, A: ArrayLike | None, B: ArrayLike | None,
                 C: ArrayLike | None, D: ArrayLike | None = None,
                 ts: float | None = None, names: Mapping | None = None,
                 _handle=None) -> None:
        if _handle is not None:
            self._handle = ffi.gc(_handle, lib.kiwi_lti_free)
            return
        if A is None and B is None and C is None:
            if D is None:
                raise ValueError("LTI: a static gain needs D")
            d = np.atleast_2d(floats(D, "D"))
            n, (p, m) = 0, d.shape
            a = b = c = None
        else:
            a = np.atleast_2d(floats(A, "A"))
            n = a.shape[0]
            b = floats(B, "B")
            c = floats(C, "C")
            m = b.shape[1] if b.ndim == 2 else (1 if n else b.size)
            p = c.shape[0] if c.ndim == 2 else 1
            a = as_matrix(a, (n, n), "A")
            b = as_matrix(b, (n, m), "B")
            c = as_matrix(c, (p, n), "C")
        d = as_matrix(np.zeros((p, m)) if D is None else D, (p, m), "D")
        if ts is not None and not (isinstance(ts, (int, float)) and ts > 0):
            raise ValueError(f"LTI: ts = {ts!r}: None (continuous) or a "
                             "sampling time > 0 in s")
        out = ffi.new("kiwi_lti **")
        err = new_error()
        check(lib.kiwi_lti_create(out, n, m, p, float(ts or 0.0), ptr(a),
                                  ptr(b), ptr(c), ptr(d), err), err)
        self._handle = ffi.gc(out[0], lib.kiwi_lti_free)
        for kind, values in (names or {}).items():
            if kind not in _KINDS:
                raise ValueError(f"LTI: names: '{kind}': states, inputs or "
                                 "outputs")
            self.set_names(kind, values)

    @classmethod
    def _wrap(cls, handle):
        return cls(None, None, None, _handle=handle)

    @classmethod
    def from_scipy(cls, system) -> "LTI":
        """The LTI of a scipy.signal StateSpace (or anything with A, B, C,
        D and dt: None for continuous)."""
        ss = system.to_ss() if hasattr(system, "to_ss") else system
        dt = getattr(ss, "dt", None)
        return cls(ss.A, ss.B, ss.C, ss.D, ts=None if not dt else float(dt))

    @classmethod
    def from_json(cls, contents: str, source: str = "json") -> "LTI":
        """The system of a JSON text as `kiwi model --format json` writes
        it."""
        data = text(contents, "contents")
        return cls._wrap(create(lib.kiwi_lti_parse_json, "kiwi_lti", data,
                                len(data), text(source, "source")))

    def to_json(self) -> str:
        """The JSON text of the system (matrices, names, units, ts)."""
        length = ffi.new("size_t *")
        err = new_error()
        size = check(lib.kiwi_lti_write_json(self._handle, ffi.NULL, 0,
                                             length, err), err)
        buffer = ffi.new("char[]", size + 1)
        check(lib.kiwi_lti_write_json(self._handle, buffer, size + 1, length,
                                      err), err)
        return ffi.string(buffer, length[0]).decode()

    def to_scipy(self):
        """A scipy.signal.StateSpace (dt for a discrete system)."""
        from scipy import signal
        if self.ts is None:
            return signal.StateSpace(self.A, self.B, self.C, self.D)
        return signal.StateSpace(self.A, self.B, self.C, self.D, dt=self.ts)

    def copy(self) -> "LTI":
        """An independent copy."""
        return LTI._wrap(create(lib.kiwi_lti_copy, "kiwi_lti", self._handle))

    # sizes and matrices
    @property
    def states(self) -> int:
        """n, the number of states."""
        return int(lib.kiwi_lti_state_count(self._handle))

    @property
    def inputs(self) -> int:
        """m, the number of inputs."""
        return int(lib.kiwi_lti_input_count(self._handle))

    @property
    def outputs(self) -> int:
        """p, the number of outputs."""
        return int(lib.kiwi_lti_output_count(self._handle))

    @property
    def ts(self) -> float | None:
        """The sampling time in s, or None for a continuous system."""
        ts = lib.kiwi_lti_ts(self._handle)
        return None if ts == 0.0 else ts

    def _matrix(self, which, rows, cols):
        if rows * cols == 0:
            return np.zeros((rows, cols))
        data = lib.kiwi_lti_data(self._handle, which)
        array = np.frombuffer(ffi.buffer(data, 8 * rows * cols),
                              dtype=np.float64).reshape(rows, cols).copy()
        return array

    @property
    def A(self):
        """The state matrix, (n, n)."""
        return self._matrix(lib.KIWI_LTI_A, self.states, self.states)

    @property
    def B(self):
        """The input matrix, (n, m)."""
        return self._matrix(lib.KIWI_LTI_B, self.states, self.inputs)

    @property
    def C(self):
        """The output matrix, (p, n)."""
        return self._matrix(lib.KIWI_LTI_C, self.outputs, self.states)

    @property
    def D(self):
        """The feedthrough matrix, (p, m)."""
        return self._matrix(lib.KIWI_LTI_D, self.outputs, self.inputs)

    def names(self, kind: str) -> list[str]:
        """The names of "states", "inputs" or "outputs"."""
        count = {"states": self.states, "inputs": self.inputs,
                 "outputs": self.outputs}[kind]
        return [ffi.string(lib.kiwi_lti_name(self._handle, _KINDS[kind], k))
                .decode() for k in range(count)]

    def units(self, kind: str) -> list[str]:
        """The units of "states", "inputs" or "outputs" ("" when none)."""
        count = {"states": self.states, "inputs": self.inputs,
                 "outputs": self.outputs}[kind]
        return [ffi.string(lib.kiwi_lti_unit(self._handle, _KINDS[kind], k))
                .decode() for k in range(count)]

    def set_names(self, kind: str, values: Iterable) -> None:
        """Names (or (name, unit) pairs) of "states", "inputs" or
        "outputs", one each."""
        values = list(values)
        count = len(self.names(kind))
        if len(values) != count:
            raise ValueError(f"names: {len(values)} {kind} names, the system "
                             f"has {count}")
        err = new_error()
        for k, value in enumerate(values):
            name, unit = (value, "") if isinstance(value, str) else value
            check(lib.kiwi_lti_set_name(self._handle, _KINDS[kind], k,
                                        text(name, "name"),
                                        text(unit, "unit"), err), err)

    def __repr__(self):
        kind = "continuous" if self.ts is None else f"discrete, ts={self.ts}"
        return (f"<kiwidrive.LTI {kind}: {self.states} states, "
                f"{self.inputs} inputs, {self.outputs} outputs>")

    # analysis
    def poles(self) -> np.ndarray:
        """The eigenvalues of A (1/s, or z for a discrete system), sorted."""
        n = self.states
        out = empty(max(n, 1), 2)
        err = new_error()
        check(lib.kiwi_lti_poles(self._handle, ptr(out), 2 * n, err), err)
        return pairs_to_complex(out[:n])

    def zeros(self) -> np.ndarray:
        """The invariant zeros (transmission zeros of a minimal system)."""
        n = self.states
        out = empty(max(n, 1), 2)
        count = ffi.new("size_t *")
        err = new_error()
        check(lib.kiwi_lti_zeros(self._handle, _analysis_options(), ptr(out),
                                 n, count, ffi.NULL, err), err)
        return pairs_to_complex(out[:count[0]])

    def structure(self) -> dict:
        """Controllability and observability (staircase forms): a dict of
        ctrb_rank, obsv_rank, controllable, observable, stabilizable,
        detectable."""
        out = ffi.new("kiwi_structure *")
        out.version = lib.KIWI_STRUCTURE_VERSION
        err = new_error()
        check(lib.kiwi_lti_structure(self._handle, _analysis_options(), out,
                                     err), err)
        return {"ctrb_rank": out.ctrb_rank, "obsv_rank": out.obsv_rank,
                "controllable": bool(out.controllable),
                "observable": bool(out.observable),
                "stabilizable": bool(out.stabilizable),
                "detectable": bool(out.detectable)}

    def is_controllable(self) -> bool:
        """Whether (A, B) is controllable."""
        return self.structure()["controllable"]

    def is_observable(self) -> bool:
        """Whether (A, C) is observable."""
        return self.structure()["observable"]

    def stability(self) -> str:
        """"stable", "marginal" or "unstable"."""
        out = ffi.new("kiwi_stability *")
        err = new_error()
        check(lib.kiwi_lti_stability(self._handle, _analysis_options(), out,
                                     ffi.NULL, err), err)
        return ffi.string(lib.kiwi_stability_name(out[0])).decode()

    def dc_gain(self) -> np.ndarray:
        """The steady-state gain, (p, m); +-inf where an integrator makes
        it infinite."""
        p, m = self.outputs, self.inputs
        out = empty(p, m)
        err = new_error()
        check(lib.kiwi_lti_dc_gain(self._handle, _analysis_options(), ptr(out),
                                   p * m, ffi.NULL, err), err)
        return out

    def _transfer(self):
        out = ffi.new("kiwi_transfer **")
        err = new_error()
        check(lib.kiwi_transfer_create(out, self._handle, _analysis_options(),
                                       err), err)
        return ffi.gc(out[0], lib.kiwi_transfer_free)

    def tf(self) -> list[list[tuple[np.ndarray, np.ndarray]]]:
        """Every channel's transfer function as (num, den) coefficient arrays,
        highest power first, den monic: a list of p lists of m pairs, each
        on its own minimal realisation."""
        t = self._transfer()
        view = ffi.new("kiwi_tf_view *")
        err = new_error()
        rows = []
        for i in range(self.outputs):
            row = []
            for j in range(self.inputs):
                check(lib.kiwi_transfer_tf(t, i, j, view, err), err)
                num = np.frombuffer(ffi.buffer(
                    view.num, 8 * (view.num_degree + 1)), np.float64).copy()
                den = np.frombuffer(ffi.buffer(
                    view.den, 8 * (view.den_degree + 1)), np.float64).copy()
                row.append((num, den))
            rows.append(row)
        return rows

    def zpk(self) -> list[list[tuple[np.ndarray, np.ndarray, float]]]:
        """Every channel's zeros, poles and gain: a list of p lists of m
        (zeros, poles, gain) triples (complex arrays, a float)."""
        t = self._transfer()
        view = ffi.new("kiwi_zpk_view *")
        err = new_error()
        rows = []
        for i in range(self.outputs):
            row = []
            for j in range(self.inputs):
                check(lib.kiwi_transfer_zpk(t, i, j, view, err), err)
                z = np.frombuffer(ffi.buffer(view.zeros, 16 * view.zero_count),
                                  np.float64) if view.zero_count else []
                q = np.frombuffer(ffi.buffer(view.poles, 16 * view.pole_count),
                                  np.float64) if view.pole_count else []
                row.append((pairs_to_complex(z), pairs_to_complex(q),
                            view.gain))
            rows.append(row)
        return rows

    def freqresp(self, w: ArrayLike) -> np.ndarray:
        """The frequency response at w (rad/s): a complex array of shape
        (outputs, inputs, len(w)), as python-control's."""
        w = as_vector(w, None, "w")
        p, m, count = self.outputs, self.inputs, w.size
        re, im = empty(p, m, count), empty(p, m, count)
        err = new_error()
        check(lib.kiwi_lti_freqresp(self._handle, ptr(w), count, ptr(re),
                                    ptr(im), p * m * count, err), err)
        return re + 1j * im

    def bode(self, w: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Magnitude (dB) and phase (deg, unwrapped) at w (rad/s): two arrays
        of shape (outputs, inputs, len(w))."""
        w = as_vector(w, None, "w")
        p, m, count = self.outputs, self.inputs, w.size
        mag, phase = empty(p, m, count), empty(p, m, count)
        err = new_error()
        check(lib.kiwi_lti_bode(self._handle, ptr(w), count, ptr(mag),
                                ptr(phase), p * m * count, err), err)
        return mag, phase

    def _response(self, function, t_end, dt, rtol, atol):
        steps = ffi.new("size_t *")
        err = new_error()
        options = _sim_options(rtol, atol)
        size = function(self._handle, float(t_end), float(dt), options,
                        ffi.NULL, 0, steps, err)
        check(size, err)
        p, m, k = self.outputs, self.inputs, steps[0]
        y = empty(m, p, k)
        check(function(self._handle, float(t_end), float(dt), options, ptr(y),
                       m * p * k, steps, err), err)
        return dt * np.arange(k), np.transpose(y, (2, 1, 0)).copy()

    def step(self, t_end: float, dt: float, rtol: float | None = None,
             atol: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Unit step responses of every input from rest on 0, dt, ..,
        t_end (s): (t, y) with y of shape (len(t), outputs, inputs)."""
        return self._response(lib.kiwi_lti_step_response, t_end, dt, rtol,
                              atol)

    def impulse(self, t_end: float, dt: float, rtol: float | None = None,
                atol: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Unit impulse responses, laid out as step()'s."""
        return self._response(lib.kiwi_lti_impulse_response, t_end, dt, rtol,
                              atol)

    def c2d(self, ts: float, method: str = "zoh",
            prewarp: float | None = None) -> "LTI":
        """The system sampled at ts (s): method zoh, foh, tustin, prewarp
        (at prewarp rad/s), matched, impulse, euler or backward."""
        return LTI._wrap(create(lib.kiwi_lti_c2d, "kiwi_lti", self._handle,
                                float(ts), _c2d_options(method, prewarp)))

    def d2c(self, method: str = "zoh", prewarp: float | None = None
            ) -> "LTI":
        """The continuous system of a sampled one: zoh, tustin or prewarp."""
        return LTI._wrap(create(lib.kiwi_lti_d2c, "kiwi_lti", self._handle,
                                _c2d_options(method, prewarp)))


def model(params: Params) -> LTI:
    """The linear model of a robot (kiwi_model_create): the Kiwi's 9 states
    or a layout's 6 + N, with the library's names and units."""
    if not isinstance(params, Params):
        raise TypeError("model: a Params")
    return LTI._wrap(create(lib.kiwi_model_create, "kiwi_lti",
                            params._handle))
