"""Simulation against SciPy's lsim, the extended model, the real-time
stepper (one step and the batch call against scipy.signal.dlsim), the
controller and the live simulation; no leak over a million calls."""
import resource

import numpy as np
import pytest
from scipy import signal

import kiwidrive as kd


def test_simulate_against_lsim(ethon_model):
    t = np.linspace(0.0, 0.1, 101)
    u = np.column_stack([12 * np.sin(40 * t), np.ones_like(t), -t])
    y, x = kd.simulate(ethon_model, t, u, hold="linear", return_x=True)
    assert y.shape == (101, 12) and x.shape == (101, 9)
    _, yy, xx = signal.lsim(ethon_model.to_scipy(), u, t)
    np.testing.assert_allclose(y, yy, rtol=1e-5, atol=1e-6)


def test_extended_model_pose(ethon):
    model = kd.extended_model(ethon)
    t = np.linspace(0.0, 0.5, 6)
    y = kd.simulate(model, t, np.tile([1.0, 0.0, -1.0], (6, 1)))
    assert y.shape == (6, 15)  # the linear outputs, then x, y, phi_z
    assert abs(y[-1, 12]) + abs(y[-1, 13]) > 0.0
    with pytest.raises(kd.KiwiError) as why:
        kd.simulate(kd.extended_model(ethon, saturation=True), t)
    assert "V_supply" in str(why.value)


def test_stepper_against_dlsim(ethon_model):
    d = ethon_model.c2d(0.001)
    stepper = kd.Stepper(d)
    u = np.random.default_rng(7).normal(size=(200, 3))
    ys = np.array([stepper.step(row) for row in u])
    stepper.reset()
    batch = stepper.run(u)
    np.testing.assert_array_equal(ys, batch)
    _, yy, _ = signal.dlsim(d.to_scipy(), u)
    np.testing.assert_allclose(batch, yy, rtol=1e-9, atol=1e-12)
    assert stepper.state.shape == (9,)
    with pytest.raises(ValueError):
        stepper.step([1.0, 2.0])
    with pytest.raises(ValueError):
        stepper.run(np.ones((4, 2)))
    with pytest.raises(kd.KiwiError):
        kd.Stepper(ethon_model)  # continuous


def test_controller_of_a_gain():
    law = kd.LTI(None, None, None, [[1.0, -2.0]], ts=0.01)
    controller = kd.Controller(law, references=1)
    assert controller.step([3.0], [1.0]) == pytest.approx([1.0])


def test_live(ethon_model):
    live = kd.Live(ethon_model)
    live.set_input([1.0, 1.0, 1.0])
    live.advance(0.02)
    t, x, y = live.read()
    assert t == pytest.approx(0.02) and x.shape == (9,) and y.shape == (12,)
    live.reset()
    assert live.read()[0] == 0.0
    with pytest.raises(ValueError):
        live.set_input([1.0])


def test_no_leak_over_a_million_calls(ethon_model):
    stepper = kd.Stepper(ethon_model.c2d(0.001))
    u = np.ones(3)
    for _ in range(20000):  # warm up the allocator and NumPy's caches
        stepper.step(u)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    for _ in range(1000000):
        stepper.step(u)
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
    assert grown < 2048  # KiB: a leak of 8 bytes a call would be 8 MB


def test_controller_of_a_discrete_pi():
    # u[k] = kp e[k] + ki T sum e: x[k+1] = x + T e, u = ki x + kp e
    kp, ki, T = 0.5, 4.0, 0.01
    law = kd.LTI([[1.0]], [[T, -T]], [[ki]], [[kp, -kp]], ts=T)
    controller = kd.Controller(law, references=1)
    assert (controller.references, controller.measurements) == (1, 1)
    x, rng = 0.0, np.random.default_rng(3)
    for _ in range(50):
        r, y = rng.normal(), rng.normal()
        e = r - y
        assert controller.step([r], [y])[0] == pytest.approx(ki * x + kp * e,
                                                              rel=1e-12)
        x += T * e


def test_live_extended(ethon):
    live = kd.Live(kd.extended_model(ethon, friction=False))
    assert (live.states, live.outputs) == (12, 15)
    live.set_input([2.0, 0.0, -2.0])
    live.advance(0.1)
    t, x, y = live.read()
    alone = kd.simulate(kd.extended_model(ethon), [0.0, 0.1],
                        np.tile([2.0, 0.0, -2.0], (2, 1)))
    np.testing.assert_allclose(y, alone[-1], rtol=1e-6, atol=1e-9)
