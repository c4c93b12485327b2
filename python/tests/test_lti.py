"""LTI: NumPy round trips (shapes, dtypes, order, names), and the analyses
against SciPy: c2d (cont2discrete), freqresp and bode (signal.freqresp),
step responses (signal.step / lsim), poles (numpy.linalg.eigvals)."""
import numpy as np
import pytest
from scipy import signal  # noqa: F401 (cont2discrete, lsim)

import kiwidrive as kd


def test_round_trip_keeps_shapes_and_order():
    A = np.array([[0.0, 1.0], [-2.0, -3.0]])
    B = np.array([[0.0, 1.0], [1.0, 0.5]])
    C = np.array([[1.0, 0.0], [0.25, 1.0], [3.0, 4.0]])
    D = np.arange(6.0).reshape(3, 2)
    sys = kd.LTI(A, B, C, D, names={"inputs": ["a", ("b", "V")]})
    for got, want in ((sys.A, A), (sys.B, B), (sys.C, C), (sys.D, D)):
        assert got.dtype == np.float64 and got.shape == want.shape
        np.testing.assert_array_equal(got, want)
    assert sys.names("inputs") == ["a", "b"] and sys.units("inputs")[1] == "V"
    assert sys.ts is None
    back = kd.LTI.from_json(sys.to_json())
    np.testing.assert_array_equal(back.C, C)
    assert back.names("inputs") == ["a", "b"]
    via = kd.LTI.from_scipy(sys.to_scipy())
    np.testing.assert_array_equal(via.D, D)


def test_model_names(ethon_model):
    sys = ethon_model
    assert (sys.states, sys.inputs, sys.outputs) == (9, 3, 12)
    assert sys.names("inputs") == ["u_1", "u_2", "u_3"]
    assert sys.names("outputs")[9:] == ["v_xi", "v_eta", "omega"]


def test_poles_against_numpy(ethon_model):
    ours = np.sort_complex(ethon_model.poles())
    theirs = np.sort_complex(np.linalg.eigvals(ethon_model.A))
    np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-9)


def response(A, B, C, D, points):
    """C (zI - A)^-1 B + D at the complex points, by numpy.linalg.solve:
    (outputs, inputs, len(points))."""
    n = A.shape[0]
    out = [C @ np.linalg.solve(z * np.eye(n) - A, B) + D for z in points]
    return np.moveaxis(np.array(out), 0, -1)


@pytest.mark.parametrize("method", ["zoh", "foh", "bilinear", "euler",
                                    "backward_diff"])
def test_c2d_against_scipy(ethon_model, method):
    ours_name = {"bilinear": "tustin", "backward_diff": "backward"}.get(
        method, method)
    d = ethon_model.c2d(0.01, method=ours_name)
    A, B, C, D, _ = signal.cont2discrete(
        (ethon_model.A, ethon_model.B, ethon_model.C, ethon_model.D), 0.01,
        method=method)
    assert d.ts == 0.01
    np.testing.assert_allclose(d.A, A, rtol=1e-9, atol=1e-12)
    # foh and Tustin have several state coordinates: compare what the
    # systems do, their responses on the unit circle
    z = np.exp(1j * np.linspace(0.01, 3.0, 7))
    mine = response(d.A, d.B, d.C, d.D, z)
    theirs = response(A, B, C, D, z)
    assert np.linalg.norm(mine - theirs) <= 1e-8 * np.linalg.norm(theirs)


def test_d2c_inverts_c2d(ethon_model):
    back = ethon_model.c2d(0.001).d2c()
    np.testing.assert_allclose(back.A, ethon_model.A, rtol=1e-6, atol=1e-6)


def test_freqresp_and_bode_against_scipy(ethon_model):
    w = np.logspace(-1, 4, 50)
    H = ethon_model.freqresp(w)
    assert H.shape == (12, 3, 50) and H.dtype == np.complex128
    m = ethon_model
    theirs = response(m.A, m.B, m.C, m.D, 1j * w)
    for k in range(w.size):  # relative to the response's size there
        error = np.linalg.norm(H[:, :, k] - theirs[:, :, k])
        assert error <= 1e-9 * np.linalg.norm(theirs[:, :, k])
    mag, phase = ethon_model.bode(w)
    np.testing.assert_allclose(mag[4, 1], 20 * np.log10(np.abs(H[4, 1])),
                               rtol=1e-10, atol=1e-10)


def test_step_against_scipy(ethon_model):
    t, y = ethon_model.step(0.05, 0.001)
    assert y.shape == (t.size, 12, 3)
    sub = signal.StateSpace(ethon_model.A, ethon_model.B[:, [0]],
                            ethon_model.C, ethon_model.D[:, [0]])
    _, yy, _ = signal.lsim(sub, np.ones_like(t), t)
    np.testing.assert_allclose(y[:, 3, 0], yy[:, 3], rtol=1e-6, atol=1e-6)


def test_analysis(ethon_model):
    assert ethon_model.is_controllable()
    assert ethon_model.stability() == "marginal"  # the wheel angles
    gain = ethon_model.dc_gain()
    assert gain.shape == (12, 3) and np.isinf(gain[0, 0])
    tf = ethon_model.tf()
    num, den = tf[3][0]
    assert den[0] == 1.0 and len(tf) == 12 and len(tf[0]) == 3
    zeros, poles, k = ethon_model.zpk()[3][0]
    assert poles.dtype == np.complex128 and k != 0.0
    assert ethon_model.zeros().size == 0


def test_static_gain_and_bad_shapes():
    gain = kd.LTI(None, None, None, [[2.0, 0.0]])
    assert (gain.states, gain.inputs, gain.outputs) == (0, 2, 1)
    with pytest.raises(ValueError):
        kd.LTI([[1.0, 0.0]], [[1.0]], [[1.0]])
    with pytest.raises(ValueError):
        kd.LTI([[np.nan]], [[1.0]], [[1.0]])
    with pytest.raises(TypeError):
        kd.LTI([["a"]], [[1.0]], [[1.0]])
    with pytest.raises(ValueError):
        kd.LTI([[-1.0]], [[1.0]], [[1.0]], ts=-1.0)
    with pytest.raises(ValueError):
        kd.LTI([[-1.0]], [[1.0]], [[1.0]], names={"inputs": ["a", "b"]})
    with pytest.raises(kd.KiwiError):
        kd.LTI([[-1.0]], [[1.0]], [[1.0]]).c2d(0.1, method="nonsense")
    with pytest.raises(kd.KiwiError):
        kd.LTI([[-1.0]], [[1.0]], [[1.0]]).c2d(-0.1)


def second_order():
    """A lightly damped SISO system: 4 / (s^2 + 0.4 s + 4)."""
    return kd.LTI([[0.0, 1.0], [-4.0, -0.4]], [[0.0], [4.0]], [[1.0, 0.0]])


@pytest.mark.filterwarnings("ignore:Badly conditioned")  # SciPy's ss2tf
def test_siso_against_scipy_bode_tf_zpk_impulse():
    sys = second_order()
    w = np.logspace(-1, 1.5, 200)
    mag, phase = sys.bode(w)
    _, smag, sphase = signal.bode(sys.to_scipy(), w)
    np.testing.assert_allclose(mag[0, 0], smag, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(phase[0, 0], sphase, rtol=1e-9, atol=1e-9)
    num, den = sys.tf()[0][0]
    snum, sden = signal.ss2tf(sys.A, sys.B, sys.C, sys.D)
    np.testing.assert_allclose(den, sden, rtol=1e-12)
    # SciPy's numerator carries rounding (-3e-16 s) in its leading terms
    lead = snum[0].size - num.size
    np.testing.assert_allclose(num, snum[0][lead:], rtol=1e-12)
    assert np.all(np.abs(snum[0][:lead]) < 1e-12)
    zeros, poles, gain = sys.zpk()[0][0]
    _, sp, sk = signal.ss2zpk(sys.A, sys.B, sys.C, sys.D)
    assert zeros.size == 0
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(sp),
                               rtol=1e-12)
    assert gain == pytest.approx(sk, rel=1e-12)
    t, y = sys.impulse(5.0, 0.01)
    _, sy = signal.impulse(sys.to_scipy(), T=t)
    np.testing.assert_allclose(y[:, 0, 0], sy, rtol=1e-6, atol=1e-7)
