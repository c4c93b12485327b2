"""Parameter sweeps and Monte Carlo studies (kiwi/sweep.h): a JSON
specification, its samples computed on every core (the GIL released), the
rows as a NumPy array in sample order."""
from __future__ import annotations

import os

import numpy as np

from ._arrays import text
from ._errors import check, create, new_error
from ._kiwi import ffi, lib

__all__ = ["Sweep"]


@ffi.def_extern()
def kiwidrive_sweep_row(sample, status, values, count, user):
    """kiwi_sweep_run's row callback: the row into the run's arrays."""
    run = ffi.from_handle(user)
    k = sample - run["first"]
    run["values"][k, :] = np.frombuffer(ffi.buffer(values, 8 * count),
                                        np.float64)
    run["status"][k] = status
    return 0


class Sweep:
    """A sweep specification (docs/sweeps.md): Sweep(text) or
    Sweep.load(path). .columns names the varied parameters, then the
    metrics' columns; .samples counts them; .sample(k) computes one row;
    .run(threads=0) all of them: (values (samples, columns), status
    (samples,), 0 for a sample that went well, a negative KIWI_E* status
    for one that did not; its row is NaN)."""

    def __init__(self, contents: str, origin: str = "spec") -> None:
        data = text(contents, "contents")
        self._handle = ffi.gc(create(lib.kiwi_sweep_parse, "kiwi_sweep", data,
                                     len(data), text(origin, "origin")),
                              lib.kiwi_sweep_free)

    @classmethod
    def load(cls, path: str | os.PathLike) -> "Sweep":
        with open(os.fspath(path), encoding="utf-8") as f:
            return cls(f.read(), os.fspath(path))

    @property
    def samples(self) -> int:
        return int(lib.kiwi_sweep_sample_count(self._handle))

    @property
    def columns(self) -> list[str]:
        return [ffi.string(lib.kiwi_sweep_column_name(self._handle, k))
                .decode() for k in
                range(lib.kiwi_sweep_column_count(self._handle))]

    def sample(self, k: int) -> tuple[np.ndarray, int]:
        """Row k: (values, status)."""
        if not isinstance(k, int) or not 0 <= k < self.samples:
            raise ValueError(f"sample {k!r}: 0 to {self.samples - 1}")
        count = lib.kiwi_sweep_column_count(self._handle)
        values = np.zeros(count)
        status = ffi.new("int *")
        err = new_error()
        check(lib.kiwi_sweep_sample(self._handle, k, ffi.cast(
            "double *", ffi.from_buffer(values)), count, status, err), err)
        return values, status[0]

    def run(self, threads: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Every sample on `threads` threads (0: every core)."""
        count = lib.kiwi_sweep_column_count(self._handle)
        state = {"first": 0, "values": np.full((self.samples, count), np.nan),
                 "status": np.zeros(self.samples, dtype=np.int32)}
        options = ffi.new("kiwi_sweep_options *")
        lib.kiwi_sweep_options_init(options, lib.KIWI_SWEEP_OPTIONS_VERSION)
        options.threads = int(threads)
        handle = ffi.new_handle(state)
        err = new_error()
        check(lib.kiwi_sweep_run(self._handle, options,
                                 lib.kiwidrive_sweep_row, handle, err), err)
        return state["values"], state["status"]
