"""Design against SciPy: lqr and kalman against solve_continuous_are /
solve_discrete_are, place against the closed-loop eigenvalues (and
place_poles' poles), margin and norm against closed forms, feedback."""
import numpy as np
import pytest
from scipy import linalg, signal

import kiwidrive as kd


def assert_close_in_norm(got, want, tol):
    """||got - want|| <= tol ||want|| (Frobenius): entries far below the
    matrix's scale carry the solvers' rounding, not their answer."""
    assert np.linalg.norm(got - want) <= tol * np.linalg.norm(want)


def test_lqr_against_care(ethon_model):
    sys = ethon_model
    Q, R = np.eye(9), 0.1 * np.eye(3)
    K, S, E = kd.lqr(sys, Q, R)
    X = linalg.solve_continuous_are(sys.A, sys.B, Q, R)
    assert_close_in_norm(S, X, 1e-9)
    assert_close_in_norm(K, np.linalg.solve(R, sys.B.T @ X), 1e-9)
    closed = np.linalg.eigvals(sys.A - sys.B @ K)
    np.testing.assert_allclose(np.sort_complex(E), np.sort_complex(closed),
                               rtol=1e-8)


def test_dlqr_against_dare(ethon_model):
    d = ethon_model.c2d(0.001)
    Q, R = np.eye(9), np.eye(3)
    K, S, _ = kd.lqr(d, Q, R)
    X = linalg.solve_discrete_are(d.A, d.B, Q, R)
    assert_close_in_norm(S, X, 1e-9)


def test_kalman_against_care(ethon_model):
    sys = ethon_model
    Qn, Rn = np.eye(3), 0.01 * np.eye(12)
    L, P, _ = kd.kalman(sys, Qn, Rn)
    X = linalg.solve_continuous_are(sys.A.T, sys.C.T, sys.B @ Qn @ sys.B.T,
                                    Rn)
    # 1e-6: the library's Kalman solution of the Ethon has a relative
    # residual of 5e-8 (its report says so), SciPy's 1.5e-12 here
    assert_close_in_norm(P, X, 1e-6)
    assert_close_in_norm(L, X @ sys.C.T @ np.linalg.inv(Rn), 1e-6)


def test_place_against_place_poles():
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -2.0, -3.0]])
    B = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    sys = kd.LTI(A, B, np.eye(3))
    wanted = np.array([-1.0, -2.0 + 1.0j, -2.0 - 1.0j])
    K = kd.place(sys, wanted)
    got = np.sort_complex(np.linalg.eigvals(A - B @ K))
    ref = signal.place_poles(A, B, wanted).computed_poles
    np.testing.assert_allclose(got, np.sort_complex(wanted), atol=1e-8)
    np.testing.assert_allclose(np.sort_complex(ref), got, atol=1e-8)


def test_margin_closed_form():
    # L = 10 / (s + 1): |L| = 1 at w = sqrt(99), the phase -atan(w)
    gm, pm, wcg, wcp = kd.margin(kd.LTI([[-1.0]], [[1.0]], [[10.0]]))
    assert np.isinf(gm) and np.isnan(wcg)
    assert wcp == pytest.approx(np.sqrt(99.0), rel=1e-9)
    assert pm == pytest.approx(180 - np.degrees(np.arctan(np.sqrt(99.0))),
                               rel=1e-9)


def test_norms_closed_form():
    sys = kd.LTI([[-2.0]], [[1.0]], [[3.0]])  # 3 / (s + 2)
    assert kd.norm(sys) == pytest.approx(3.0 / np.sqrt(4.0), rel=1e-12)
    assert kd.norm(sys, np.inf) == pytest.approx(1.5, rel=1e-9)
    with pytest.raises(ValueError):
        kd.norm(sys, 1)


def test_feedback_and_connections():
    g = kd.LTI([[-1.0]], [[1.0]], [[1.0]])
    closed = kd.feedback(g, 4.0)  # 1 / (s + 5)
    np.testing.assert_allclose(closed.poles(), [-5.0])
    assert kd.series(g, g).states == 2
    assert kd.append(g, g).inputs == 2
    np.testing.assert_allclose(kd.parallel(g, g).dc_gain(), [[2.0]])
    with pytest.raises(ValueError):
        kd.feedback(g, 1.0, inputs=[-1])
    with pytest.raises(kd.KiwiError):
        kd.feedback(g, 1.0, inputs=[5])


def test_bad_weights(ethon_model):
    with pytest.raises(ValueError):
        kd.lqr(ethon_model, np.eye(3), np.eye(3))
    with pytest.raises(kd.KiwiError) as why:
        kd.lqr(ethon_model, -np.eye(9), np.eye(3))
    assert why.value.name == "KIWI_EARG"
    with pytest.raises(ValueError):
        kd.place(ethon_model, [-1.0, -2.0])


def test_antiwindup_of_a_pi_and_limits():
    """A PI (kp 2, ki 5, T = 0.1 s) as a law of [r, y]: W = 1 / C with
    A - W C = 0 (the closed form); a controller with limits keeps its
    outputs inside them, counts the clipped steps, and its anti-windup
    cuts the overshoot of y+ = 0.9 y + 0.1 u that windup makes."""
    kp, ki, ts = 2.0, 5.0, 0.1
    law = kd.LTI([[1.0]], [[ts, -ts]], [[ki]], [[kp, -kp]], ts=ts)
    W, radius = kd.antiwindup(law)
    assert W.shape == (1, 1)
    assert W[0, 0] == pytest.approx(1.0 / ki, rel=1e-15)
    assert radius <= 1e-15

    def overshoot(gain):
        c = kd.Controller(law, references=1)
        c.set_limits([-1.5], [1.5], gain)
        y, peak = 0.0, 0.0
        for _ in range(400):
            u = c.step([1.0], [y])
            assert -1.5 <= u[0] <= 1.5
            y = 0.9 * y + 0.1 * u[0]
            peak = max(peak, y)
        assert y == pytest.approx(1.0, abs=1e-6)
        assert c.saturated > 0
        return peak - 1.0

    plain, conditioned = overshoot(None), overshoot(W)
    assert plain > 0.2 and conditioned < 0.5 * plain
    with pytest.raises(ValueError):
        kd.Controller(law, references=1).set_limits([0.0, 1.0])
    with pytest.raises(kd.ArgumentError, match="is above upper"):
        kd.Controller(law, references=1).set_limits([1.0], [-1.0])
    with pytest.raises(kd.ArgumentError, match="must be discrete"):
        kd.antiwindup(kd.LTI([[-1.0]], [[1.0]], [[1.0]]))
