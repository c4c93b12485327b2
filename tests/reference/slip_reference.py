#!/usr/bin/env python3
"""Golden values of test_cli_fit.c's slip test, by their own route (NumPy,
docs/model.md's J and T4 = J^-1, not the library): the no-slip
displacement of driving/gray_exp18.csv from its measured wheel speeds
(motor rad/s, the other sense: -w / 16 at the wheel; the trapezoidal rule,
the heading first), the camera's displacement at 1.84 mm per pixel.
  /usr/bin/python3 tests/reference/slip_reference.py     (from the root)
"""
import math

import numpy as np

rows = [l.strip().rstrip(";").split(";")
        for l in open("data/robotino2/driving/gray_exp18.csv")]
names, d = rows[2], np.array([[float(x) for x in r] for r in rows[3:]])
c = {n: i for i, n in enumerate(names)}
t = d[:, c["t"]] / 1000
w = -d[:, [c["m1vel"], c["m2vel"], c["m3vel"]]] / 16
l, r, beta = 0.132, 0.040, math.radians(60)
J = np.array([[math.sin(a), -math.cos(a), -l]
              for a in (beta, math.pi, -beta)]) / r
b = w @ np.linalg.inv(J).T
x = y = ph = 0.0
for i in range(1, len(t)):
    dt, v = t[i] - t[i - 1], (b[i] + b[i - 1]) / 2
    mid = ph + 0.5 * dt * v[2]
    ph += dt * v[2]
    x += dt * (math.cos(mid) * v[0] - math.sin(mid) * v[1])
    y += dt * (math.sin(mid) * v[0] + math.cos(mid) * v[1])
X, Y = d[:, c["xpos"]] * 0.00184, d[:, c["ypos"]] * 0.00184
wheels, camera = math.hypot(x, y), math.hypot(X[-1] - X[0], Y[-1] - Y[0])
print(f"wheels {wheels:.17g} camera {camera:.17g} slip {1 - camera / wheels:.17g}"
      f" heading {math.degrees(ph):.17g}")
