"""kiwidrive: Python bindings of libkiwidrive, the drivetrain model of
omnidirectional robots (the Kiwi drive of Raj & Czmerk and any layout of 3
to 8 omni or mecanum wheels), through cffi in API mode. Arrays are NumPy
float64 in row-major order; units are SI. See docs/python.md."""
from ._errors import (ArgumentError, CountError, KiwiError, KiwiIOError,
                      KiwiMemoryError, NumericError, ParameterError,
                      ParseError, SingularError, SizeError, StoppedError,
                      UnavailableError)
from ._kiwi import ffi as _ffi
from ._kiwi import lib as _lib
from .design import (antiwindup, append, feedback, kalman, lqr, margin, norm, parallel,
                     place, series, stability_margins)
from .ident import Measurement, fit, ident, validate
from .lti import LTI, model
from .params import Params
from .realtime import Controller, Live, Stepper
from .simulate import ExtendedModel, extended_model, simulate
from .sweep import Sweep

__version__ = _ffi.string(_lib.kiwi_version_string()).decode()

#: Whether the linked library has SLICOT (LQR, Kalman, zeros, norms, ...);
#: without it those calls raise UnavailableError.
HAS_SLICOT = bool(_lib.kiwi_build_has(_lib.KIWI_FEATURE_SLICOT))

__all__ = ["KiwiError", "ArgumentError", "KiwiMemoryError", "KiwiIOError",
           "ParseError", "ParameterError", "SingularError", "NumericError",
           "SizeError", "CountError", "StoppedError", "UnavailableError",
           "HAS_SLICOT", "Params", "LTI",
           "model", "antiwindup", "extended_model", "ExtendedModel", "simulate", "lqr",
           "kalman", "place", "margin", "stability_margins", "norm",
           "feedback", "series", "parallel", "append", "Stepper",
           "Controller", "Live", "Measurement", "validate", "fit", "ident",
           "Sweep"]
