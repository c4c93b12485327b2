"""The library's status codes as exceptions: every failing C call raises a
KiwiError subclass carrying the status, its name and the library's message
(which says what was wrong and where)."""
from ._kiwi import ffi, lib

__all__ = ["KiwiError", "ArgumentError", "KiwiMemoryError", "KiwiIOError",
           "ParseError", "ParameterError", "SingularError", "NumericError",
           "SizeError", "CountError", "StoppedError"]


class KiwiError(Exception):
    """A libkiwidrive call failed. `status` is the C status code (negative),
    `name` its name (e.g. "KIWI_EPARAM"), the message the library's."""

    def __init__(self, status, message):
        self.status = status
        self.name = ffi.string(lib.kiwi_status_name(status)).decode()
        super().__init__(message or ffi.string(
            lib.kiwi_status_text(status)).decode())


class ArgumentError(KiwiError, ValueError):
    """KIWI_EARG: an invalid argument."""


class KiwiMemoryError(KiwiError, MemoryError):
    """KIWI_ENOMEM: out of memory."""


class KiwiIOError(KiwiError, OSError):
    """KIWI_EIO: a file could not be read or written."""


class ParseError(KiwiError, ValueError):
    """KIWI_EPARSE: malformed input (a file, JSON, a specification)."""


class ParameterError(KiwiError, ValueError):
    """KIWI_EPARAM: a parameter is missing, unknown or out of bounds."""


class SingularError(KiwiError, ArithmeticError):
    """KIWI_ESINGULAR: a singular configuration (a pole where a response is
    asked for, a singular inertia, ...)."""


class NumericError(KiwiError, ArithmeticError):
    """KIWI_ENUMERIC: a numerical method failed (CVODE, a Riccati
    solution, an overflow)."""


class SizeError(KiwiError):
    """KIWI_ESIZE: an output buffer was too small (a bug of the binding)."""


class CountError(KiwiError, ValueError):
    """KIWI_ECOUNT: a wrong number of values."""


class StoppedError(KiwiError):
    """KIWI_ESTOPPED: a callback stopped the call."""


class UnavailableError(KiwiError, NotImplementedError):
    """KIWI_EUNAVAILABLE: the linked library was built without the part
    this call needs (-DKIWI_SLICOT=OFF leaves out SLICOT)."""


_BY_STATUS = {-1: ArgumentError, -2: KiwiMemoryError, -3: KiwiIOError,
              -4: ParseError, -5: ParameterError, -6: SingularError,
              -7: NumericError, -8: SizeError, -9: CountError,
              -10: StoppedError, -11: UnavailableError}


def new_error():
    """A fresh kiwi_error for one call."""
    return ffi.new("kiwi_error *")


def check(status, err):
    """Raises the KiwiError of a negative status with err's message;
    returns a non-negative status unchanged."""
    if status >= 0:
        return status
    message = ffi.string(err.message).decode("utf-8", "replace")
    raise _BY_STATUS.get(status, KiwiError)(status, message)


def create(function, kind, *args):
    """Calls the C constructor function(out, *args, err) and returns the
    new handle (a `kind *`), or raises its KiwiError."""
    out = ffi.new(kind + " **")
    err = new_error()
    check(function(out, *args, err), err)
    return out[0]
