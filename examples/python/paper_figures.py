"""The paper's figures of the Ethon (Raj & Czmerk, Figs. 4-7): the wheel
speeds and body velocities of a 1 V step on motor 1, and the checks that
examples/validation.c prints: block 2 does not move xi', equal turning
rates from each motor, a small cross effect, separated time constants.

    python3 examples/python/paper_figures.py [FOLDER]
"""
import numpy as np

import kiwidrive as kd
from _figure import path, pyplot

sys = kd.model(kd.Params.builtin("ethon"))
t, y = sys.step(0.3, 1e-4)  # y[time, output, input]
out = sys.names("outputs")
xi, omega = out.index("v_xi"), out.index("omega")

# 1. a step on motor 2 does not move the robot along xi (as 2 is on xi's axis)
print(f"1. block 2 on xi': peak {np.max(np.abs(y[:, xi, 1])):.3g} m/s per V "
      f"(block 1: {np.max(np.abs(y[:, xi, 0])):.3g})")
# 2. each motor turns the robot at the same rate
rates = [y[-1, omega, j] for j in range(3)]
print("2. omega per V from blocks 1, 2, 3: "
      + " ".join(f"{r:.3g}" for r in rates) + " rad/s")
assert np.allclose(rates, rates[0], rtol=1e-9)
# 3. the cross effect of motor 1 on wheel 2 under an impulse
ti, yi = sys.impulse(0.3, 1e-4)
d1, d2 = out.index("dphi_1"), out.index("dphi_2")
cross = np.max(np.abs(yi[:, d2, 0])) / np.max(np.abs(yi[:, d1, 0]))
print(f"3. cross effect: wheel 2 peaks at {100 * cross:.1f} % of wheel 1")
# 4. the electrical and mechanical time constants from the poles
rates = np.sort(-np.real(sys.poles()))
rates = rates[rates > 1e-9]
print(f"4. time constants: electrical {1e3 / rates[-1]:.3g} ms, mechanical "
      f"{1e3 / rates[0]:.3g} ms, ratio {rates[-1] / rates[0]:.0f}")

plt = pyplot()
if plt is not None:
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for j in range(3):
        top.plot(t, y[:, out.index(f"dphi_{j + 1}"), 0],
                 label=f"wheel {j + 1}")
    top.set_ylabel("wheel speed (rad/s)")
    top.legend()
    for k, name in ((xi, "v_xi (m/s)"), (out.index("v_eta"), "v_eta (m/s)"),
                    (omega, "omega (rad/s)")):
        bottom.plot(t, y[:, k, 0], label=name)
    bottom.set_xlabel("t (s)")
    bottom.legend()
    fig.suptitle("Ethon: 1 V step on motor 1")
    fig.savefig(path("paper_step.png"), dpi=100)
    print("wrote", path("paper_step.png"))
