"""Robot parameters (kiwi/params.h): a parameter file, the built-in MOGI
Ethon, item access by name in SI units."""
from __future__ import annotations

import os

from ._arrays import text
from ._errors import check, create, new_error
from ._kiwi import ffi, lib

__all__ = ["Params", "names"]


def names() -> list[tuple[str, str, str]]:
    """Every parameter name the library knows, with its SI unit and
    description: a list of (name, unit, description)."""
    out = []
    for k in range(lib.kiwi_params_name_count()):
        out.append(tuple(ffi.string(f(k)).decode() for f in (
            lib.kiwi_params_name, lib.kiwi_params_unit,
            lib.kiwi_params_description)))
    return out


def _index_of(name):
    for k in range(lib.kiwi_params_name_count()):
        if ffi.string(lib.kiwi_params_name(k)).decode() == name:
            return k
    return -1


class Params:
    """A robot's parameters. Values are SI (m, kg, rad, V, A, s); a file may
    give other units (deg, mm, rpm...), which loading converts. `p["R_1"]`
    reads a value, `p["R_1"] = 1.6` sets one (checked against its bounds),
    `"wheels" in p` says whether the robot has that parameter,
    `kiwidrive.params.names()` lists them all with units."""

    def __init__(self, handle):
        if handle == ffi.NULL:
            raise ValueError("Params: a NULL handle")
        self._handle = ffi.gc(handle, lib.kiwi_params_free)

    @classmethod
    def load(cls, path: str | os.PathLike) -> "Params":
        """Reads a parameter file (CSV: name,value,unit,description)."""
        return cls(create(lib.kiwi_params_load, "kiwi_params",
                          text(os.fspath(path), "path")))

    @classmethod
    def parse(cls, contents: str, source: str = "text") -> "Params":
        """Reads the text of a parameter file; `source` names it in
        messages."""
        data = text(contents, "contents")
        return cls(create(lib.kiwi_params_parse, "kiwi_params", data,
                          len(data), text(source, "source")))

    @classmethod
    def builtin(cls, name: str = "ethon") -> "Params":
        """The built-in robot: "ethon", the MOGI Ethon of the paper."""
        if name != "ethon":
            raise ValueError(f"Params.builtin: '{name}': the built-in robot "
                             "is 'ethon'")
        return cls(create(lib.kiwi_params_create_ethon, "kiwi_params"))

    def copy(self) -> "Params":
        """An independent copy."""
        return Params(create(lib.kiwi_params_copy, "kiwi_params",
                             self._handle))

    def __getitem__(self, name: str) -> float:
        value = ffi.new("double *")
        err = new_error()
        check(lib.kiwi_params_get(self._handle, text(name, "name"), value,
                                  err), err)
        return value[0]

    def __setitem__(self, name: str, value: float) -> None:
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise TypeError(f"{name}: a number in SI units, not "
                            f"{type(value).__name__}")
        err = new_error()
        check(lib.kiwi_params_set(self._handle, text(name, "name"),
                                  float(value), err), err)

    def __contains__(self, name: object) -> bool:
        k = _index_of(name) if isinstance(name, str) else -1
        return k >= 0 and lib.kiwi_params_applies(self._handle, k) == 1

    def keys(self) -> list[str]:
        """The names that apply to this robot (a Kiwi's or a layout's)."""
        return [n for k, (n, _, _) in enumerate(names())
                if lib.kiwi_params_applies(self._handle, k) == 1]

    @property
    def wheels(self) -> int:
        """The number of wheels: 3 for a Kiwi, N for a layout."""
        return int(lib.kiwi_layout_wheel_count(self._handle))

    def __repr__(self):
        return f"<kiwidrive.Params of {self.wheels} wheels>"
