"""An LQR design on the Ethon sampled at 1 ms and its sampled loop: the
discrete LQR gain (kd.lqr on the zoh model), the closed loop stepped on
the allocation-free stepper from an initial wheel-speed error, one C call
for all 500 steps, against the same loop stepped in NumPy.

    python3 examples/python/lqr_sampled_loop.py [FOLDER]
"""
import numpy as np

import kiwidrive as kd
from _figure import path, pyplot

plant = kd.model(kd.Params.builtin("ethon")).c2d(1e-3)
n = plant.states
Q = np.diag([1e-3] * 3 + [1.0] * 3 + [0.0] * 3)  # angles, speeds
R = 0.1 * np.eye(plant.inputs)            # volts^2
K, S, poles = kd.lqr(plant, Q, R)
print("discrete LQR poles |z|:", np.round(np.sort(np.abs(poles))[-3:], 6))
assert np.all(np.abs(poles) < 1.0)

closed = kd.LTI(plant.A - plant.B @ K, np.zeros((n, 1)),
                np.vstack([plant.C, -K]), ts=1e-3)
stepper = kd.Stepper(closed)
x0 = np.zeros(n)
x0[3:6] = [10.0, -5.0, 2.0]  # wheel speeds off by this much, rad/s
stepper.reset(x0)
y = stepper.run(np.zeros((500, 1)))  # outputs, then the voltages u = -K x

x, check = x0.copy(), []
for _ in range(500):  # the same loop in NumPy
    check.append(plant.C @ x)
    x = (plant.A - plant.B @ K) @ x
print("largest difference from NumPy's loop:",
      f"{np.max(np.abs(np.array(check) - y[:, :plant.outputs])):.2e}")
print(f"wheel 1 after 0.5 s: {y[-1, 3]:.2e} rad/s; peak voltage "
      f"{np.max(np.abs(y[:, plant.outputs:])):.2f} V")

plt = pyplot()
if plt is not None:
    t = 1e-3 * np.arange(500)
    fig, ax = plt.subplots(figsize=(7, 4))
    for j in range(3):
        ax.plot(t, y[:, 3 + j], label=f"wheel {j + 1} speed error (rad/s)")
    ax.set_xlabel("t (s)")
    ax.legend()
    ax.set_title("Ethon: discrete LQR at 1 ms")
    fig.savefig(path("lqr_loop.png"), dpi=100)
    print("wrote", path("lqr_loop.png"))
