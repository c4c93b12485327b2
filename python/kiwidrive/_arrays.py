"""NumPy arrays to and from the C layout: every matrix the library takes is
row-major float64 (C order) of an exact shape; shapes and types are checked
here, before anything reaches C."""
import numpy as np

from ._kiwi import ffi


def floats(value, name):
    """value as a float64 array (any shape), or TypeError naming `name`."""
    if value is None:
        raise TypeError(f"{name}: an array of numbers, not None")
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as why:
        raise TypeError(f"{name}: not an array of numbers ({why})") from None


def as_matrix(value, shape, name):
    """value as a C-contiguous float64 array of `shape` (a tuple; a scalar
    or a 1-D array of the right size for a 1 x k or k x 1 shape), or
    ValueError / TypeError naming `name`."""
    array = floats(value, name)
    if array.shape != tuple(shape):
        if array.size == int(np.prod(shape)) and (
                array.ndim <= 1 or 1 in shape):
            array = array.reshape(shape)
        else:
            raise ValueError(f"{name}: shape {array.shape}, want "
                             f"{tuple(shape)}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: the values must be finite")
    return np.ascontiguousarray(array)


def as_vector(value, length, name, finite=True):
    """value as a 1-D float64 array of `length` (None: any)."""
    try:
        array = np.ascontiguousarray(np.asarray(value, dtype=np.float64)
                                     .reshape(-1))
    except (TypeError, ValueError) as why:
        raise TypeError(f"{name}: not an array of numbers ({why})") from None
    if length is not None and array.size != length:
        raise ValueError(f"{name}: {array.size} values, want {length}")
    if finite and not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: the values must be finite")
    return array


def ptr(array):
    """A `double *` into a float64 array (None: NULL); the array must stay
    alive as long as the pointer is used."""
    if array is None:
        return ffi.NULL
    return ffi.cast("double *", ffi.from_buffer(array))


def empty(*shape):
    """A C-ordered float64 array to receive a result."""
    return np.zeros(shape, dtype=np.float64)


def pairs_to_complex(values):
    """(re, im) pairs, as the library gives poles and zeros, as complex."""
    values = np.asarray(values).reshape(-1, 2)
    return values[:, 0] + 1j * values[:, 1]


def complex_to_pairs(values, name):
    """A list of complex numbers (conjugates in pairs) as (re, im) pairs."""
    array = np.asarray(values, dtype=np.complex128).reshape(-1)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: the values must be finite")
    out = np.empty((array.size, 2))
    out[:, 0] = array.real
    out[:, 1] = array.imag
    return np.ascontiguousarray(out)


def text(value, name):
    """A str as the bytes C takes (UTF-8, no NUL)."""
    if not isinstance(value, str):
        raise TypeError(f"{name}: a str, not {type(value).__name__}")
    data = value.encode("utf-8")
    if b"\0" in data:
        raise ValueError(f"{name}: contains a NUL character")
    return data
