"""Measured runs and identification (kiwi/measurement.h, run.h, fit.h,
run_system.h): a measured table, the model of a run inside the robot's
speed loop against its logs (validate), the grey-box fit of parameters
(fit) and the black box of every motor (ident). The runs' columns are the
Robotino 2 logs' names by default, for as many motors as the robot has
wheels (m1setvel.., m1vel.., m1cur..)."""
from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike

from ._arrays import as_vector, ptr, text
from ._errors import check, create, new_error
from ._kiwi import ffi, lib
from .lti import LTI
from .params import Params

__all__ = ["Measurement", "validate", "fit", "ident"]


class Measurement:
    """A measured table: times t (s, increasing) and named columns.
    Measurement.load(path, format="auto"|"robotino2"|"csv"|"udea"); the
    Robotino 2 logs (';', three header rows, t in ms) are detected by a ';'
    in the first line; "udea" is a CSV whose repeated time stamps are
    dropped (the udea-kiwi logs of data/udea-kiwi). m.t, m.names, m["m1vel"] (a copy), len(m) rows."""

    def __init__(self, handle):
        self._handle = ffi.gc(handle, lib.kiwi_measurement_free)

    @classmethod
    def load(cls, path: str | os.PathLike, format: str = "auto"
             ) -> "Measurement":
        path = os.fspath(path)
        if format == "auto":
            with open(path, "rb") as f:
                format = "robotino2" if b";" in f.readline() else "csv"
        fmt = ffi.new("kiwi_measurement_format *")
        lib.kiwi_measurement_format_init(fmt,
                                         lib.KIWI_MEASUREMENT_FORMAT_VERSION)
        if format == "robotino2":
            fmt.delimiter = b";"
            fmt.header_rows, fmt.name_row, fmt.unit_row = 3, 3, 2
        elif format == "udea":
            fmt.drop_repeated_times = 1
        elif format != "csv":
            raise ValueError(f"Measurement.load: format '{format}': auto, "
                             "robotino2, csv or udea")
        return cls(create(lib.kiwi_measurement_load, "kiwi_measurement",
                          text(path, "path"), fmt))

    @classmethod
    def from_arrays(cls, t: ArrayLike, columns: Mapping[str, ArrayLike]
                    ) -> "Measurement":
        """A measurement of times t (s) and columns, a dict name -> values
        (len(t) each)."""
        t = as_vector(t, None, "t")
        names = list(columns)
        values = np.ascontiguousarray(np.stack(
            [as_vector(columns[n], t.size, n) for n in names]))
        keep = [ffi.new("char[]", text(n, "column name")) for n in names]
        array = ffi.new("const char *[]", keep)
        return cls(create(lib.kiwi_measurement_create, "kiwi_measurement",
                          t.size, len(names), ptr(t), ptr(values), array,
                          ffi.NULL))

    def __len__(self) -> int:
        return int(lib.kiwi_measurement_row_count(self._handle))

    @property
    def t(self) -> np.ndarray:
        """The times, s."""
        return np.frombuffer(ffi.buffer(lib.kiwi_measurement_time(
            self._handle), 8 * len(self)), np.float64).copy()

    @property
    def names(self) -> list[str]:
        """The columns' names (the time's not among them)."""
        return [ffi.string(lib.kiwi_measurement_name(self._handle, k))
                .decode() for k in
                range(lib.kiwi_measurement_column_count(self._handle))]

    def hampel(self, columns: str | Sequence[str], k: float = 3.0,
               half_width: int = 3, min_deviation: float = 0.0
               ) -> tuple["Measurement", int]:
        """A copy with the single-row spikes of the named columns replaced
        by their window's median (the Hampel identifier,
        kiwi_measurement_hampel): a value more than max(k * 1.4826 MAD,
        min_deviation) from the median of the 2 half_width + 1 values
        around it. Returns (the copy, how many values were replaced)."""
        if isinstance(columns, str):
            columns = [columns]
        names = [ffi.new("char[]", text(c, "column name")) for c in columns]
        if not names:
            raise ValueError("Measurement.hampel: name a column")
        if isinstance(half_width, bool) or not isinstance(half_width, int):
            raise TypeError("Measurement.hampel: half_width is a whole "
                            f"number, not {type(half_width).__name__}")
        if half_width < 1:
            raise ValueError(f"Measurement.hampel: half_width {half_width}: "
                             "at least 1")
        o = ffi.new("kiwi_hampel_options *")
        lib.kiwi_hampel_options_init(o, lib.KIWI_HAMPEL_OPTIONS_VERSION)
        o.half_width = half_width
        o.k = float(k)
        o.min_deviation = float(min_deviation)
        out = ffi.new("kiwi_measurement **")
        replaced = ffi.new("size_t *")
        err = new_error()
        array = ffi.new("const char *[]", names)
        check(lib.kiwi_measurement_hampel(out, self._handle, array,
                                          len(names), o, replaced, err), err)
        return Measurement(out[0]), int(replaced[0])

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            k = self.names.index(name)
        except ValueError:
            raise KeyError(f"no column named '{name}'") from None
        return np.frombuffer(ffi.buffer(lib.kiwi_measurement_values(
            self._handle, k), 8 * len(self)), np.float64).copy()


def _columns(motors):
    c = ffi.new("kiwi_run_columns *")
    lib.kiwi_run_columns_init(c, lib.KIWI_RUN_COLUMNS_VERSION)
    c.motors = motors
    return c


def _measures(fit):
    m = fit.motors
    k = lib.KIWI_RUN_MAX_MOTORS
    return {"motors": m,
            "speed_rms": list(fit.motor_rms[0:m]),
            "current_rms": list(fit.motor_rms[k:k + m]),
            "speed_relative": list(fit.motor_relative[0:m]),
            "current_relative": list(fit.motor_relative[k:k + m]),
            "speed_beyond_quantisation": list(fit.motor_floor_removed[0:m]),
            "fit_percent": list(fit.motor_fit[0:m]) +
            list(fit.motor_fit[k:k + m]),
            "speed_pooled": fit.pooled[0], "current_pooled": fit.pooled[1]}


def validate(model: Params | LTI, run: Measurement
             ) -> tuple[dict, np.ndarray, np.ndarray | None]:
    """A run against a model, as `kiwi validate` measures it: model a Params
    (the robot inside its speed loop, kiwi_run_simulate) or a discrete LTI
    black box (speeds only). Returns (measures, speed, current): a dict of
    the errors per motor and pooled, and the model's series (rows, motors;
    current None for a black box)."""
    if not isinstance(run, Measurement):
        raise TypeError("validate: run, a Measurement")
    rows = len(run)
    fit = ffi.new("kiwi_run_fit *")
    fit.version = lib.KIWI_RUN_FIT_VERSION
    err = new_error()
    if isinstance(model, Params):
        m = model.wheels
        c = _columns(m)
        speed, current = np.zeros((rows, m)), np.zeros((rows, m))
        check(lib.kiwi_run_simulate(model._handle, run._handle, c, ptr(speed),
                                    rows * m, ptr(current), rows * m, err),
              err)
    elif isinstance(model, LTI):
        m = model.inputs
        c = _columns(m)
        speed, current = np.zeros((rows, m)), None
        check(lib.kiwi_run_simulate_system(model._handle, run._handle, c,
                                           ptr(speed), rows * m, err), err)
    else:
        raise TypeError("validate: a Params or an LTI black box")
    check(lib.kiwi_run_compare(run._handle, c, ptr(speed), ptr(current), fit,
                               err), err)
    return _measures(fit), speed, current


def fit(start: Params, runs: Iterable[Measurement], free: Iterable[str],
        starts: int = 3, current_weight: float = 1.0, threads: int = 0,
        fixed: Sequence[Mapping[str, float]] | None = None
        ) -> tuple[Params, dict]:
    """Grey-box identification (kiwi_fit, Levenberg-Marquardt): the
    parameters named in `free` (NAME, NAME_* tied over the wheels, or
    NAME@GROUP) fitted to the runs (Measurements) from `start` (Params).
    fixed: one dict a run of parameters that run alone sets (or None).
    Returns (fitted Params, report dict of value, stderr, identifiable,
    correlation, cost, start_cost, iterations, evaluations, rank)."""
    runs = list(runs)
    free = list(free)
    if not runs or not free:
        raise ValueError("fit: at least one run and one free name")
    if not isinstance(start, Params) or not all(
            isinstance(r, Measurement) for r in runs):
        raise TypeError("fit: start, a Params; runs, Measurements")
    fixed = fixed or [{}] * len(runs)
    if len(fixed) != len(runs):
        raise ValueError("fit: one fixed dict a run")
    keep = []
    items = ffi.new("kiwi_fit_run[]", len(runs))
    for k, (run, own) in enumerate(zip(runs, fixed)):
        names = [ffi.new("char[]", text(n, "fixed name")) for n in own]
        values = np.array([float(v) for v in own.values()] or [0.0])
        keep += [names, values, ffi.new("const char *[]", names or [ffi.NULL])]
        items[k].data = run._handle
        items[k].fixed_count = len(own)
        items[k].fixed_names = keep[-1]
        items[k].fixed_values = ptr(values)
        items[k].group = ffi.NULL
    free_c = [ffi.new("char[]", text(n, "free name")) for n in free]
    free_array = ffi.new("const char *[]", free_c)
    options = ffi.new("kiwi_fit_options *")
    lib.kiwi_fit_options_init(options, lib.KIWI_FIT_OPTIONS_VERSION)
    options.starts = int(starts)
    options.current_weight = float(current_weight)
    options.threads = int(threads)
    report = ffi.new("kiwi_fit_report *")
    report.version = lib.KIWI_FIT_REPORT_VERSION
    out = ffi.new("kiwi_params **")
    err = new_error()
    check(lib.kiwi_fit(out, start._handle, items, len(runs), free_array,
                       len(free), options, report, err), err)
    n = len(free)
    result = {"value": dict(zip(free, report.value[0:n])),
              "stderr": dict(zip(free, report.stderr_[0:n])),
              "identifiable": dict(zip(free, map(bool,
                                                 report.identifiable[0:n]))),
              "correlation": np.array(
                  list(report.correlation[0:n * n])).reshape(n, n),
              "cost": report.cost, "start_cost": report.start_cost,
              "iterations": report.iterations,
              "evaluations": report.evaluations, "rank": report.rank}
    return Params(out[0]), result


def ident(runs: Iterable[Measurement], ts: float = 0.03, order: int = 0,
          motors: int = 3) -> LTI:
    """The black box of every motor (kiwi_run_identify, subspace N4SID):
    each motor's set-point to its speed identified from all runs at the
    sampling time ts (s), order 0 choosing it from the singular values; a
    discrete LTI of `motors` inputs and outputs."""
    runs = list(runs)
    if not runs:
        raise ValueError("ident: at least one run")
    if not all(isinstance(r, Measurement) for r in runs):
        raise TypeError("ident: runs, Measurements")
    handles = ffi.new("const kiwi_measurement *[]", [r._handle for r in runs])
    options = ffi.new("kiwi_subspace_options *")
    lib.kiwi_subspace_options_init(options, lib.KIWI_SUBSPACE_OPTIONS_VERSION)
    options.order = int(order)
    return LTI._wrap(create(lib.kiwi_run_identify, "kiwi_lti", handles,
                            len(runs), _columns(motors), float(ts), options,
                            ffi.NULL))
