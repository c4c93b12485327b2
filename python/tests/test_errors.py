"""No call crashes the interpreter: the NULL, size, shape and type paths
each raise a clear Python exception (ValueError / TypeError before C, a
KiwiError with the library's message from C), and the exceptions carry
the status."""
import numpy as np
import pytest

import kiwidrive as kd
from kiwidrive._kiwi import ffi


def test_error_hierarchy():
    with pytest.raises(kd.KiwiError) as why:
        kd.LTI([[1.0]], [[1.0]], [[1.0]]).c2d(0.0)
    error = why.value
    assert isinstance(error, ValueError) and error.status == -1
    assert error.name == "KIWI_EARG" and "kiwi_lti_c2d" in str(error)
    assert issubclass(kd.SingularError, ArithmeticError)
    assert issubclass(kd.KiwiIOError, OSError)


@pytest.mark.parametrize("bad", [None, "x", [[1.0, 2.0]], [[np.inf]],
                                 [[1 + 2j]], np.zeros((0, 0))])
def test_bad_matrices_before_c(bad):
    with pytest.raises((TypeError, ValueError)):
        kd.LTI(bad, [[1.0]], [[1.0]])


def test_empty_and_odd_arrays(ethon_model):
    with pytest.raises(kd.KiwiError) as why:
        ethon_model.freqresp([])
    assert "no frequencies" in str(why.value)
    with pytest.raises(ValueError):
        ethon_model.freqresp([np.nan])
    with pytest.raises(kd.KiwiError):
        ethon_model.freqresp([-1.0])
    with pytest.raises(ValueError):
        kd.simulate(ethon_model, [])
    with pytest.raises(ValueError):
        kd.simulate(ethon_model, [0.0, 1.0], np.ones((3, 3)))
    with pytest.raises(kd.KiwiError):
        kd.simulate(ethon_model, [1.0, 0.0])  # times not increasing
    with pytest.raises(ValueError):
        kd.simulate(ethon_model, [0.0, 1.0], x0=[1.0])
    with pytest.raises(TypeError):
        kd.simulate("not a system", [0.0, 1.0])
    with pytest.raises(kd.KiwiError):
        ethon_model.step(-1.0, 0.1)
    stepper = kd.Stepper(ethon_model.c2d(0.01))
    assert stepper.run(np.zeros((0, 3))).shape == (0, 12)


def test_handles_and_lifetimes(ethon):
    with pytest.raises(ValueError):
        kd.Params(ffi.NULL)
    model = kd.model(ethon)
    del ethon  # the model keeps no pointer into the parameters
    assert model.states == 9
    copy = model.copy()
    del model
    assert copy.poles().size == 9


def test_names_and_indices(ethon_model):
    with pytest.raises(ValueError):
        ethon_model.set_names("inputs", ["a"])
    with pytest.raises(KeyError):
        ethon_model.names("wheels")
    with pytest.raises(TypeError):
        kd.margin(ethon_model, input="u_1")
    with pytest.raises(kd.KiwiError):
        kd.margin(ethon_model, input=7)
    with pytest.raises(kd.KiwiError):
        kd.Controller(ethon_model)  # a continuous law
    with pytest.raises(ValueError):
        kd.Controller(ethon_model.c2d(0.01), references=-1)
    for call in (lambda: kd.Controller("law"), lambda: kd.model(None),
                 lambda: kd.validate(ethon_model, "run"),
                 lambda: kd.ident(["run"]), lambda: kd.Stepper(None),
                 lambda: kd.lqr(ethon_model, None, None)):
        with pytest.raises(TypeError):
            call()


def test_slicot_feature_is_reported(ethon_model):
    """kd.HAS_SLICOT says what the build has; without SLICOT the functions
    that need it raise UnavailableError naming themselves."""
    if kd.HAS_SLICOT:
        assert kd.lqr(ethon_model, np.eye(9), np.eye(3))[0].shape == (3, 9)
        return
    with pytest.raises(kd.UnavailableError, match="kiwi_lti_lqr.*SLICOT"):
        kd.lqr(ethon_model, np.eye(9), np.eye(3))
