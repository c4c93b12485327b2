"""Controller design and interconnection (kiwi/design.h, margin.h, norm.h,
connect.h), after python-control's conventions: lqr returns (K, S, E),
kalman (L, P, E), margin (gm, pm, wcg, wcp), norm a number, feedback an
LTI. Weights are row-major float64 matrices."""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from ._arrays import as_matrix, complex_to_pairs, empty, pairs_to_complex, ptr
from ._errors import check, create, new_error
from ._kiwi import ffi, lib
from .lti import LTI

__all__ = ["lqr", "kalman", "place", "margin", "stability_margins", "norm",
           "feedback", "series", "parallel", "append"]


def _report():
    report = ffi.new("kiwi_riccati_report *")
    report.version = lib.KIWI_RICCATI_REPORT_VERSION
    return report


def lqr(sys: LTI, Q: ArrayLike, R: ArrayLike, N: ArrayLike | None = None
        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The LQR gain of u = -K x minimising the integral (continuous sys) or
    sum (discrete sys) of x'Qx + u'Ru + 2x'Nu: (K, S, E) with K (m, n), the
    Riccati solution S (n, n) and the closed-loop poles E (complex, n)."""
    n, m = sys.states, sys.inputs
    q = as_matrix(Q, (n, n), "Q")
    r = as_matrix(R, (m, m), "R")
    cross = None if N is None else as_matrix(N, (n, m), "N")
    K, S, E = empty(m, n), empty(n, n), empty(max(n, 1), 2)
    err = new_error()
    check(lib.kiwi_lti_lqr(sys._handle, ptr(q), ptr(r), ptr(cross), ptr(K),
                           m * n, ptr(S), n * n, ptr(E), 2 * n, _report(),
                           err), err)
    return K, S, pairs_to_complex(E[:n])


def kalman(sys: LTI, Qn: ArrayLike, Rn: ArrayLike, Nn: ArrayLike | None = None,
           G: ArrayLike | None = None, form: str = "predictor"
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The Kalman estimator gain for process noise G w (G None: B, w of
    covariance Qn) and measurement noise v (Rn), cross covariance Nn:
    (L, P, E) with L (n, p), the error covariance P (n, n) and the
    estimator poles E. A discrete system takes form "predictor"
    (python-control's dlqe) or "filter" (MATLAB's M)."""
    n, p = sys.states, sys.outputs
    g = sys.inputs if G is None else np.asarray(G).reshape(n, -1).shape[1]
    qn = as_matrix(Qn, (g, g), "Qn")
    rn = as_matrix(Rn, (p, p), "Rn")
    nn = None if Nn is None else as_matrix(Nn, (g, p), "Nn")
    options = ffi.new("kiwi_kalman_options *")
    options.version = lib.KIWI_KALMAN_OPTIONS_VERSION
    gm = None if G is None else as_matrix(G, (n, g), "G")
    options.G = ptr(gm)
    options.g = g if G is not None else 0
    if form not in ("predictor", "filter"):
        raise ValueError(f"kalman: form '{form}': predictor or filter")
    options.form = (lib.KIWI_KALMAN_PREDICTOR if form == "predictor"
                    else lib.KIWI_KALMAN_FILTER)
    L, P, E = empty(n, p), empty(n, n), empty(max(n, 1), 2)
    err = new_error()
    check(lib.kiwi_lti_kalman(sys._handle, ptr(qn), ptr(rn), ptr(nn), options,
                              ptr(L), n * p, ptr(P), n * n, ptr(E), 2 * n,
                              _report(), err), err)
    return L, P, pairs_to_complex(E[:n])


def place(sys: LTI, poles: ArrayLike) -> np.ndarray:
    """The state feedback K (m, n) of u = -K x that puts the closed-loop
    poles at `poles` (n complex values, conjugates in pairs; SLICOT SB01BD,
    robust)."""
    n, m = sys.states, sys.inputs
    wanted = complex_to_pairs(poles, "poles")
    if wanted.shape[0] != n:
        raise ValueError(f"place: {wanted.shape[0]} poles for {n} states")
    K = empty(m, n)
    err = new_error()
    check(lib.kiwi_lti_place(sys._handle, ptr(wanted), n, ptr(K), m * n,
                             ffi.NULL, 0, err), err)
    return K


def antiwindup(law: LTI) -> tuple[np.ndarray, float]:
    """The anti-windup gain W = C^+ (states x outputs) of a discrete law
    with clipped outputs, and the spectral radius of A - W C, which the
    law's state follows while an output is clipped (kiwi_lti_antiwindup;
    NumericError when it is >= 1). For Controller.set_limits."""
    if not isinstance(law, LTI):
        raise TypeError("antiwindup: a discrete LTI law")
    W = empty(law.states, law.outputs)
    radius = ffi.new("double *")
    err = new_error()
    check(lib.kiwi_lti_antiwindup(law._handle, ptr(W), W.size, radius, err),
          err)
    return W, float(radius[0])


def stability_margins(sys: LTI, input: int = 0, output: int = 0
                      ) -> dict[str, float]:
    """The margins of the loop from `input` to `output` (0-based) closed by
    unit negative feedback: a dict of gain_margin (ratio), gain_margin_db,
    w_gain (rad/s, the phase crossover), phase_margin (deg), w_phase (rad/s,
    the gain crossover) and delay_margin (s); inf or nan where there is no
    crossing."""
    out = ffi.new("kiwi_margins *")
    out.version = lib.KIWI_MARGINS_VERSION
    err = new_error()
    input, output = _indices([input, output], "input, output")
    check(lib.kiwi_lti_margin(sys._handle, input, output, out, err), err)
    return {"gain_margin": out.gain_margin,
            "gain_margin_db": out.gain_margin_db, "w_gain": out.w_gain,
            "phase_margin": out.phase_margin, "w_phase": out.w_phase,
            "delay_margin": out.delay_margin}


def margin(sys: LTI, input: int = 0, output: int = 0
           ) -> tuple[float, float, float, float]:
    """(gm, pm, wcg, wcp), as python-control's margin: the gain margin (a
    ratio), the phase margin (deg), the phase-crossover frequency and the
    gain-crossover frequency (rad/s)."""
    m = stability_margins(sys, input, output)
    return m["gain_margin"], m["phase_margin"], m["w_gain"], m["w_phase"]


def norm(sys: LTI, p: float | str = 2) -> float:
    """The H2 norm (p=2) or the H-infinity norm (p=inf or "inf")."""
    value = ffi.new("double *")
    err = new_error()
    if p == 2:
        check(lib.kiwi_lti_norm_h2(sys._handle, value, err), err)
    elif p in (np.inf, "inf"):
        check(lib.kiwi_lti_norm_hinf(sys._handle, value, ffi.NULL, err), err)
    else:
        raise ValueError(f"norm: p = {p!r}: 2 or inf")
    return value[0]


def _indices(values, name):
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise TypeError(f"{name}: 0-based indices, not {v!r}")
        if v < 0:
            raise ValueError(f"{name}: index {v} < 0")
        out.append(int(v))
    return out


def _as_system(value, rows, cols, name):
    if isinstance(value, LTI):
        return value
    gain = as_matrix(np.broadcast_to(np.asarray(value, dtype=np.float64),
                                     (rows, cols)) if np.ndim(value) == 0
                     else value, (rows, cols), name)
    return LTI(None, None, None, gain)


def feedback(sys1: LTI, sys2: LTI | ArrayLike = 1, sign: int = -1,
             inputs: Sequence[int] | None = None,
             outputs: Sequence[int] | None = None) -> LTI:
    """sys1 with sys2 in its feedback path (u = v + sign sys2 y), over the
    inputs and outputs given (0-based lists; None: all): an LTI from v to
    y. sys2 may be an LTI or a gain (a number or a matrix)."""
    ins = list(range(sys1.inputs)) if inputs is None else _indices(inputs,
                                                                   "inputs")
    outs = (list(range(sys1.outputs)) if outputs is None
            else _indices(outputs, "outputs"))
    back = _as_system(sys2, len(ins), len(outs), "sys2")
    if sign not in (-1, 1):
        raise ValueError(f"feedback: sign {sign!r}: -1 or +1")
    i = ffi.new("size_t[]", ins or [0])
    o = ffi.new("size_t[]", outs or [0])
    return LTI._wrap(create(lib.kiwi_lti_feedback, "kiwi_lti", sys1._handle,
                            back._handle, sign, i, len(ins), o, len(outs)))


def _join(function, first, second):
    return LTI._wrap(create(function, "kiwi_lti", first._handle,
                            second._handle))


def series(first: LTI, second: LTI) -> LTI:
    """second after first: y = second(first(u))."""
    return _join(lib.kiwi_lti_series, first, second)


def parallel(first: LTI, second: LTI) -> LTI:
    """first + second on the same inputs."""
    return _join(lib.kiwi_lti_parallel, first, second)


def append(first: LTI, second: LTI) -> LTI:
    """first and second side by side (block diagonal)."""
    return _join(lib.kiwi_lti_append, first, second)
